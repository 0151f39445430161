#include "hil/ctl/control/dff_law.h"

#include <algorithm>
#include <stdexcept>

#include "hil/ctl/trajectory/reference_stream.h"

namespace hil::ctl {

DffLaw::DffLaw(const JointServoConfig& c, DffServo servo, const LawSetup& s)
    : config_(c),
      servo_(servo),
      model_(s.model),
      velocity_(c.velocity_filter_hz, s.period_s),
      d_max_(JointVector::Zero(s.model.dof())) {}

// The largest diagonal of M(q_d) per joint along the whole reference (one pass over its
// stream): M e_j = RNEA(q, 0, e_j) - G(q).
void DffLaw::prepare(const Plan& plan) {
  const int n = model_.dof();
  const JointVector zero = JointVector::Zero(n);
  ReferenceStream stream(plan);
  for (ReferenceSample r; stream.next(r);) {
    const JointVector g = model_.gravityTorque(r.q);
    for (int j = 0; j < n; ++j) {
      JointVector e = zero;
      e(j) = 1.0;
      d_max_(j) = std::max(d_max_(j), model_.inverseDynamics(r.q, zero, e)(j) - g(j));
    }
  }
}

JointVector DffLaw::feedforward(const ReferenceSample& r) const {
  return model_.inverseDynamics(r.q, r.qd, r.qdd);
}

void DffLaw::reset(const Measurement& m) {
  velocity_.reset(m.q_motor);
  torque_.setZero(m.q_motor.size());
}

const JointVector& DffLaw::update(const CycleInput& in) {
  const JointVector& q = in.measured.q_motor;
  const JointVector& qd = velocity_.update(q);
  const ReferenceSample& r = in.ref;
  if (servo_ == DffServo::kMassMatrix) {
    a_ = r.qdd + config_.kp() * (r.q - q) + config_.kv() * (r.qd - qd);
    torque_ = model_.inverseDynamics(r.q, r.qd, a_);  // M(q_d) a + V(q_d, qd_d) + G(q_d)
    return torque_;
  }
  torque_ =
      feedforward(r) +
      (config_.kp() * (r.q - q) + config_.kv() * (r.qd - qd)).cwiseProduct(d_max_);  // eqs. 18-20
  return torque_;
}

LawReport DffLaw::report() const {
  LawReport out;
  for (int j = 0; j < d_max_.size(); ++j)
    out.emplace_back("dff_inertia_kgm2_joint" + std::to_string(j + 1), d_max_(j));
  return out;
}

LawBuilder readDffLaw(const YamlReader& root, const RobotDescription&) {
  const JointServoConfig c = readJointServo(root.child("servo"));
  DffServo servo = DffServo::kPeakInertia;
  if (root.has("dff")) {
    const YamlReader d = root.child("dff");
    d.onlyKeys({"servo"});
    const std::string how = d.text("servo", "peak_inertia");
    if (how == "mass_matrix") {
      servo = DffServo::kMassMatrix;
    } else if (how != "peak_inertia") {
      d.fail("servo", "must be 'peak_inertia' or 'mass_matrix', not '" + how + "'");
    }
  }
  return [c, servo](const LawSetup& s) { return std::make_unique<DffLaw>(c, servo, s); };
}

}  // namespace hil::ctl
