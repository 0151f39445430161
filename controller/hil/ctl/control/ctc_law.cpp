#include "hil/ctl/control/ctc_law.h"

namespace hil::ctl {

CtcLaw::CtcLaw(const JointServoConfig& c, int compute_delay_samples, const LawSetup& s)
    : config_(c),
      model_(s.model),
      velocity_(c.velocity_filter_hz, s.period_s),
      delay_(compute_delay_samples) {}

void CtcLaw::reset(const Measurement& m) {
  velocity_.reset(m.q_motor);
  a_.setZero(m.q_motor.size());
  torque_.setZero(m.q_motor.size());
  computed_.setZero(m.q_motor.size());
  fresh_ = true;
}

const JointVector& CtcLaw::update(const CycleInput& in) {
  const JointVector& q = in.measured.q_motor;
  const JointVector& qd = velocity_.update(q);
  const ReferenceSample& r = in.ref;
  a_ = r.qdd + config_.kv() * (r.qd - qd) + config_.kp() * (r.q - q);  // eq. 14
  if (delay_ == 0) {
    torque_ = model_.inverseDynamics(q, qd, a_);  // eqs. 11-13
    return torque_;
  }
  torque_ = computed_;  // the last sample's
  computed_ = model_.inverseDynamics(q, qd, a_);
  if (fresh_) torque_ = computed_;  // the first sample has nothing older: its own, at once
  fresh_ = false;
  return torque_;
}

LawBuilder readCtcLaw(const YamlReader& root, const RobotDescription&) {
  const JointServoConfig c = readJointServo(root.child("servo"));
  int delay = 0;
  if (root.has("ctc")) {
    const YamlReader b = root.child("ctc");
    b.onlyKeys({"compute_delay_samples"});
    delay = static_cast<int>(b.integer("compute_delay_samples", 0, 1, 0));
  }
  return [c, delay](const LawSetup& s) { return std::make_unique<CtcLaw>(c, delay, s); };
}

}  // namespace hil::ctl
