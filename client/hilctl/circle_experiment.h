#pragma once
// `hilctl experiment circle`: the DOB-DPF paper's contouring test. For each case (a
// controller config and a payload) it resets the emulator, runs hil-controller against
// it as a separate process, pages the ground truth out as the run goes, and computes
// the contour error over the circle.
#include <string>
#include <vector>

#include "hilctl/contour_error.h"
#include "hilctl/experiment_session.h"

namespace hil::client {

struct PaperRow {
  std::string controller;
  double payload_kg = 0.0;
  ErrorStats stats;
  ErrorStats tolerance;  // how far a figure may be from the paper's (0: none stated)
  std::string remark;    // why a figure beyond its tolerance is (the README's explanation)
};

struct CaseResult {
  std::string controller;
  double payload_kg = 0.0;
  ErrorStats contour_mm;  // from ground truth
  ErrorStats tracker_mm;  // from the tracker (samples == 0: not measured)
  std::string stem;       // its files: stem.csv (controller log), stem-contour.csv, ...
  std::string remark;     // the figures beyond the paper's tolerance, and why (empty: none)
};

struct ExperimentResult {
  std::vector<CaseResult> cases;
  std::vector<PaperRow> paper;
  std::string out_dir;
  double calibration_rest_error_mm = -1.0;  // < 0: no tracker calibration
  double calibration_arm_error_mm = -1.0;   // the arm's own error at the rest points
};

ExperimentResult runCircleExperiment(const ExperimentOptions& options);

std::string formatTable(const ExperimentResult& r);
std::string formatJson(const ExperimentResult& r);

}  // namespace hil::client
