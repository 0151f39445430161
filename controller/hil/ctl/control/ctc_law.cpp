#include "hil/ctl/control/ctc_law.h"

namespace hil::ctl {

CtcLaw::CtcLaw(const JointServoConfig& c, const LawSetup& s)
    : config_(c), model_(s.model), velocity_(c.velocity_filter_hz, s.period_s) {}

void CtcLaw::reset(const Measurement& m) {
  velocity_.reset(m.q_motor);
  a_.setZero(m.q_motor.size());
  torque_.setZero(m.q_motor.size());
}

const JointVector& CtcLaw::update(const CycleInput& in) {
  const JointVector& q = in.measured.q_motor;
  const JointVector& qd = velocity_.update(q);
  const ReferenceSample& r = in.ref;
  a_ = r.qdd + config_.kv() * (r.qd - qd) + config_.kp() * (r.q - q);  // eq. 14
  torque_ = model_.inverseDynamics(q, qd, a_);                         // eqs. 11-13
  return torque_;
}

LawBuilder readCtcLaw(const YamlReader& root, const RobotDescription&) {
  const JointServoConfig c = readJointServo(root.child("servo"));
  return [c](const LawSetup& s) { return std::make_unique<CtcLaw>(c, s); };
}

}  // namespace hil::ctl
