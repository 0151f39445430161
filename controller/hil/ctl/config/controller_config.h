#pragma once
// hil-controller's configuration: the robot model it believes in (the URDF, nominal),
// its kinematics, the law and the supervision limits. Loaded once at start-up; errors
// name the file and the key. The law reads its own keys (law_factory.h).
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/model/rigid_body_model.h"
#include "hil/robot/robot_description.h"

namespace hil::ctl {

using KinematicsBuilder =
    std::function<std::unique_ptr<InverseKinematics>(const RigidBodyModel& model)>;

struct ControllerConfig {
  std::string file;
  RobotDescription robot;                                      // nominal, from the URDF
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // robot base frame (mounting)
  KinematicsBuilder kinematics;
  std::string law_name;
  LawBuilder law;
  int profiler_samples = 100;
  double feedback_timeout_s = 1.0;
  // Supervision (a real controller's safety layer): a joint that the encoders say moved
  // faster than this, or a following error beyond this, stops the run.
  double max_joint_speed_rad_s = 10.0;
  double max_following_error_rad = 0.2;  // gross: it includes the self-weight wind-up G/k
};

// `settings` (hil-controller --set) are KEY=VALUE, each set over the file's KEY before it
// is read: KEY dotted, a list's item by its index (dob.dpf_tau_s, joints.1.kp), VALUE YAML
// as the file would have it (a relative path is found as the file's own are). So a law's
// option is set through the law's own block. One in a block another law reads but this
// config's does not is ignored with a warning (an experiment sets its calibration for
// every controller it runs); a key no law reads is an error, as in the file.
ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::vector<std::string>& settings = {});

// A program file: `program: {tool_direction: [x, y, z], segments: [...]}`.
PathProgram loadProgram(const std::string& path);

}  // namespace hil::ctl
