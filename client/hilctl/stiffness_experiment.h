#pragma once
// `hilctl experiment stiffness`: the DOB-DPF paper's stiffness measurement (section 3.3).
// For each joint: the arm holds a posture with the link horizontal; a displacement probe
// is set against a point of the link; a load is applied there in 1 kg steps (a hung
// weight, or a pull over a pulley where gravity cannot load the joint); from the
// steady-state torque commands (stall torques) and the probe's gap, with L_j the gap a
// radian of joint j opens (the geometry's lever, from the controller's nominal URDF):
//   d gap = sum_j L_j d theta_j,  d theta_j = d tau_j / k_j,
// so k_i = (d tau_i / d F) L_i / (d gap_i / d F), with the part of the gap that joints
// already identified contribute (L_j tau_j / k_j) taken off first (tests run in an order
// that allows it). The stall torque's slope enters once: with lever_i = d tau_i / d F in
// place of L_i it entered squared, and the friction the dither leaves in the wrist's stall
// torques (0.3 N m against 1 N m steps) identified joint 5 up to 7 % off.
#include <string>
#include <vector>

#include "hilctl/experiment_session.h"

namespace hil::client {

struct JointStiffness {
  int joint = 0;                 // 1-based
  std::vector<double> repeats;   // identified k per repeat, N m/rad
  double mean = 0.0, std = 0.0;  // over the repeats
  double lever_m = 0.0;          // L of the tested joint (geometric)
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
