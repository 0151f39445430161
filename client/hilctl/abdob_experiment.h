#pragma once
// `hilctl experiment abdob`: the ABDOB paper's Table 1. For each case (a law and the
// plane of motion) it loads that plane's emulated arm, runs hil-controller with that
// law's config for the plane, and takes the x and y errors (the paper's y is the base z)
// over the tagged path, from the encoders' forward kinematics as the paper measures and
// from ground truth.
#include <string>
#include <vector>

#include "hilctl/contour_error.h"
#include "hilctl/experiment_session.h"

namespace hil::client {

struct AxisErrors {
  ErrorStats x, y;  // mm
};

struct AbdobCase {
  std::string controller, plane;
  AxisErrors encoders, truth;
  std::string stem;    // stem.csv (controller log), stem-errors.csv, ...
  std::string remark;  // the RMS beyond the paper's tolerance, and why (empty: none)
};

struct AbdobPaperRow {
  std::string controller;
  double rms_x = 0.0, rms_y = 0.0;  // mm
  double tolerance_mm = 0.0;        // how far each RMS may be from the paper's (0: none stated)
  std::string remark;               // why a case beyond it is (the README's explanation)
};

struct AbdobResult {
  std::vector<AbdobCase> cases;
  std::vector<AbdobPaperRow> paper;
  std::string out_dir;
};

AbdobResult runAbdobExperiment(const ExperimentOptions& options);

std::string formatAbdobTable(const AbdobResult& r);
std::string formatAbdobJson(const AbdobResult& r);

}  // namespace hil::client
