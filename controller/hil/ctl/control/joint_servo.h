#pragma once
// What the DFF paper's two laws share: per-joint error dynamics e'' + Kv e' + Kp e = 0
// with Kp = omega^2, Kv = 2 zeta omega (eqs. 16-17; the paper prints no gains, so one
// knob, omega, calibrated on its CTC baseline: SEEDS-001-002.md A.6 D3), and the joint
// velocity the encoders give: the backward difference of their angles, optionally
// through a first-order low-pass (D6).
#include <cmath>

#include "hil/ctl/model/joint_vector.h"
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

class EncoderVelocity {
 public:
  EncoderVelocity(double filter_hz, double period_s)
      : period_(period_s),
        alpha_(filter_hz > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * filter_hz * period_s) : 1.0) {}
  void reset(const JointVector& q) {
    q_prev_ = q;
    velocity_.setZero(q.size());
  }
  const JointVector& update(const JointVector& q) {
    velocity_ += alpha_ * ((q - q_prev_) / period_ - velocity_);
    q_prev_ = q;
    return velocity_;
  }

 private:
  double period_, alpha_;
  JointVector q_prev_, velocity_;
};

}  // namespace hil::ctl
