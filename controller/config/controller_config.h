#pragma once
// hil-controller's configuration: the robot model it believes in, its kinematics, the
// law and its gains. Loaded once at start-up; errors name the file and the key.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "control/semi_closed_loop.h"
#include "hil/robot/robot_description.h"
#include "model/dh_kinematics.h"
#include "trajectory/path_program.h"

namespace hil::ctl {

struct ControllerConfig {
  std::string file;
  RobotDescription robot;  // nominal, from the URDF
  std::vector<DhRow> dh;
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  enum class Law { kConventional, kDobDpf } law = Law::kConventional;
  double dob_cutoff_hz = 20.0;  // Q filter of the DOB
  double dpf_tau_s = 0.05;      // the paper's choice (section 4.1)
  int profiler_samples = 100;
  double feedback_timeout_s = 1.0;
  SemiClosedLoopOptions loop;
  std::vector<JointGains> gains;
};

ControllerConfig loadControllerConfig(const std::string& path);

// A program file: `program: {tool_direction: [x, y, z], segments: [...]}`.
PathProgram loadProgram(const std::string& path);

}  // namespace hil::ctl
