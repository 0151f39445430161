#include "hil/ctl/control/dff_law.h"

#include <algorithm>
#include <stdexcept>

namespace hil::ctl {

DffLaw::DffLaw(const JointServoConfig& c, const LawSetup& s)
    : config_(c),
      model_(s.model),
      velocity_(c.velocity_filter_hz, s.period_s),
      d_max_(JointVector::Zero(s.model.dof())) {}

// The table, and the largest diagonal of M(q_d) per joint: M e_j = RNEA(q, 0, e_j) - G(q).
void DffLaw::prepare(const Plan& plan) {
  const int n = model_.dof();
  table_.clear();
  table_.reserve(plan.samples.size());
  const JointVector zero = JointVector::Zero(n);
  for (const ReferenceSample& r : plan.samples) {
    table_.push_back(model_.inverseDynamics(r.q, r.qd, r.qdd));
    const JointVector g = model_.gravityTorque(r.q);
    for (int j = 0; j < n; ++j) {
      JointVector e = zero;
      e(j) = 1.0;
      d_max_(j) = std::max(d_max_(j), model_.inverseDynamics(r.q, zero, e)(j) - g(j));
    }
  }
}

void DffLaw::reset(const Measurement& m) {
  velocity_.reset(m.q_motor);
  torque_.setZero(m.q_motor.size());
}

const JointVector& DffLaw::update(const CycleInput& in) {
  if (in.sample >= table_.size()) throw std::logic_error("dff: a sample beyond its table");
  const JointVector& q = in.measured.q_motor;
  const JointVector& qd = velocity_.update(q);
  const ReferenceSample& r = in.ref;
  torque_ =
      table_[in.sample] +
      (config_.kp() * (r.q - q) + config_.kv() * (r.qd - qd)).cwiseProduct(d_max_);  // eqs. 18-20
  return torque_;
}

LawReport DffLaw::report() const {
  LawReport out;
  for (int j = 0; j < d_max_.size(); ++j)
    out.emplace_back("dff_inertia_kgm2_joint" + std::to_string(j + 1), d_max_(j));
  return out;
}

LawBuilder readDffLaw(const YamlReader& root, const RobotDescription&, LawOverrides&) {
  const JointServoConfig c = readJointServo(root.child("servo"));
  return [c](const LawSetup& s) { return std::make_unique<DffLaw>(c, s); };
}

}  // namespace hil::ctl
