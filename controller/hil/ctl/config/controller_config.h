#pragma once
// hil-controller's configuration: the robot model it believes in, its kinematics, the
// law and its gains. Loaded once at start-up; errors name the file and the key.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/ctl/model/dh_kinematics.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/robot/robot_description.h"
#include "hil/robot/tracker_calibration.h"

namespace hil::ctl {

struct ControllerConfig {
  std::string file;
  RobotDescription robot;  // nominal, from the URDF
  std::vector<DhRow> dh;
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  // conventional: the semi-closed loop with feedforward (Fig. 1a). dob-dpf: DPF fed by
  // the DOB (Fig. 2). tracker-dpf: DPF fed by the tracker (Fig. 1c). fully-closed: the
  // position loop on the tracker, the velocity loop on the encoders (Fig. 1b).
  enum class Law { kConventional, kDobDpf, kTrackerDpf, kFullyClosed } law = Law::kConventional;
  bool usesTracker() const { return law == Law::kTrackerDpf || law == Law::kFullyClosed; }
  std::string tracker_calibration_file;  // tracker: calibration
  TrackerCalibration tracker_calibration;
  Eigen::Vector3d t1_in_flange = Eigen::Vector3d::Zero();  // tracker: t1_in_flange_m
  double tracker_stale_s = 0.05;  // tracker: stale_after_s (12 samples at 250 Hz)
  double dob_cutoff_hz = 20.0;    // Q filter of the DOB
  double dpf_tau_s = 0.05;        // the paper's choice (section 4.1)
  int profiler_samples = 100;
  double feedback_timeout_s = 1.0;
  // Supervision (a real controller's safety layer): a joint that the encoders say moved
  // faster than this, or a following error beyond this, stops the run.
  double max_joint_speed_rad_s = 10.0;
  double max_following_error_rad = 0.2;  // gross: it includes the self-weight wind-up G/k
  SemiClosedLoopOptions loop;
  std::vector<JointGains> gains;
};

// `tracker_calibration`, when given, replaces the file named under tracker: calibration.
ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::string& tracker_calibration = "");

// A program file: `program: {tool_direction: [x, y, z], segments: [...]}`.
PathProgram loadProgram(const std::string& path);

}  // namespace hil::ctl
