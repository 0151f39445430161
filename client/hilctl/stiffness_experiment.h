#pragma once
// `hilctl experiment stiffness`: the DOB-DPF paper's stiffness measurement (section 3.3).
// For each joint: the arm holds a posture with the link horizontal; a displacement probe
// is set against a point of the link; a load is applied there in 1 kg steps (a hung
// weight, or a pull over a pulley where gravity cannot load the joint); from the
// steady-state torque commands (stall torques) and the probe's gap:
//   lever_i = d tau_i / d F,  d gap = sum_j lever_j d theta_j = sum_j lever_j^2 dF / k_j,
// so k_i = lever_i^2 / (d gap_i / d F), with the part of the gap that joints already
// identified contribute taken off first (tests run in an order that allows it).
#include <string>
#include <vector>

#include "hilctl/experiment_session.h"

namespace hil::client {

struct JointStiffness {
  int joint = 0;                 // 1-based
  std::vector<double> repeats;   // identified k per repeat, N m/rad
  double mean = 0.0, std = 0.0;  // over the repeats
  double lever_m = 0.0;          // d tau / d F of the tested joint (mean)
  double as_built = 0.0;         // the emulator's k (evaluation only)
};

struct StiffnessResult {
  std::vector<JointStiffness> joints;
  std::vector<double> loads_kg;
  int repeats = 0;
  std::string out_dir, written;  // written: the identified-stiffness file
};

StiffnessResult runStiffnessExperiment(const ExperimentOptions& options);
std::string formatStiffnessTable(const StiffnessResult& r);
std::string formatStiffnessJson(const StiffnessResult& r);

}  // namespace hil::client
