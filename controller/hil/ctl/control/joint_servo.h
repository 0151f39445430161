#pragma once
// What the DFF paper's two laws share: per-joint error dynamics e'' + Kv e' + Kp e = 0
// with Kp = omega^2, Kv = 2 zeta omega (seed 001, section Computed Torque Controller,
// eqs. 16-17; the paper prints no gains, so one knob, omega, calibrated on its CTC
// baseline: our choice), and the joint velocity the encoders give: the backward difference
// of their angles, optionally low-passed (our choice; the paper says only "measured").
#include "hil/ctl/control/filtered_difference.h"
#include "hil/model/joint_vector.h"
#include "hil/util/yaml_reader.h"

namespace hil::ctl {

struct JointServoConfig {
  double omega_rad_s = 100.0;
  double damping = 1.0;             // zeta: critically damped
  double velocity_filter_hz = 0.0;  // 0: the raw backward difference
  double kp() const { return omega_rad_s * omega_rad_s; }
  double kv() const { return 2.0 * damping * omega_rad_s; }
};

// The `servo:` block (omega_rad_s, damping, velocity_filter_hz).
inline JointServoConfig readJointServo(const YamlReader& b) {
  b.onlyKeys({"omega_rad_s", "damping", "velocity_filter_hz"});
  JointServoConfig c;
  c.omega_rad_s = b.number("omega_rad_s", 0.1, 1e5);
  c.damping = b.number("damping", 0.05, 10.0, c.damping);
  c.velocity_filter_hz = b.number("velocity_filter_hz", 0.0, 1e5, 0.0);
  return c;
}

using EncoderVelocity = FilteredDifference<JointVector>;

}  // namespace hil::ctl
