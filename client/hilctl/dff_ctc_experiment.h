#pragma once
// `hilctl experiment dff-ctc`: the DFF-vs-CTC paper's path test. For each case (a plant
// reading, a law, a payload the controllers do not know, a control period) it loads that
// plant's emulated RV-2AJ at that period, runs hil-controller with the law's config for
// that plant, and takes the path error from ground truth at micrometre resolution over
// the tagged line and over the hold after it.
#include <string>
#include <vector>

#include "hilctl/experiment_session.h"

namespace hil::client {

struct PathErrorUm {
  double max = 0.0, rms = 0.0;  // of the error vector's norm
  double max_x = 0.0, max_y = 0.0, max_z = 0.0;
  size_t samples = 0;
  double maxAxis() const;
};

struct DffCtcCase {
  std::string plant, controller, period;  // plant: "real" or "cad" in the shipped file
  double payload_kg = 0.0;
  PathErrorUm line, settle;  // settle: the hold after the line (empty if untagged)
  std::string stem;
  std::string remark;  // the max beyond the paper's tolerance, and why (empty: none)
};

struct DffCtcPaperRow {
  std::string plant;  // the plant reading the row's tolerance and remark are for ("": all)
  std::string controller;
  double payload_kg = 0.0, max_um = 0.0;
  double tolerance_um = 0.0;  // how far the max axis may be from max_um (0: none stated)
  std::string remark;         // why a case beyond it is (the README's explanation)
};

struct DffCtcResult {
  std::vector<DffCtcCase> cases;
  std::vector<DffCtcPaperRow> paper;
  std::string out_dir;
};

DffCtcResult runDffCtcExperiment(const ExperimentOptions& options);

std::string formatDffCtcTable(const DffCtcResult& r);
std::string formatDffCtcJson(const DffCtcResult& r);

}  // namespace hil::client
