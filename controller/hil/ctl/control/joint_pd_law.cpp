#include "hil/ctl/control/joint_pd_law.h"

#include "hil/ctl/control/semi_closed_loop_config.h"

namespace hil::ctl {

JointPdLaw::JointPdLaw(const JointPdConfig& c, const LawSetup& s)
    : config_(c),
      model_(s.model),
      gears_(gearRatios(s.drive)),
      velocity_(c.velocity_filter_hz, s.period_s) {
  reset({0, JointVector::Zero(s.model.dof()), hil_arm::RobotState{}});
}

void JointPdLaw::reset(const Measurement& m) {
  velocity_.reset(m.q_motor);
  torque_.setZero(m.q_motor.size());
}

const JointVector& JointPdLaw::update(const CycleInput& in) {
  const JointVector& q = in.measured.q_motor;
  const ReferenceSample& r = in.ref;
  const JointVector& qd = velocity_.update(q);
  using F = JointPdConfig::Feedforward;
  torque_.setZero(q.size());
  if (config_.feedforward == F::kGravity) torque_ = model_.gravityTorque(r.q);
  if (config_.feedforward == F::kDynamics) torque_ = model_.inverseDynamics(r.q, r.qd, r.qdd);
  for (int i = 0; i < q.size(); ++i) {
    const auto k = static_cast<size_t>(i);
    torque_(i) += config_.kp[k] * (r.q(i) - q(i)) + config_.kd[k] * (r.qd(i) - qd(i));
    if (config_.feedforward == F::kDynamics) {
      torque_(i) += config_.rotor[k] * gears_[k] * gears_[k] * r.qdd(i);
    }
  }
  return torque_;
}

LawBuilder readJointPdLaw(const YamlReader& root, const RobotDescription& robot) {
  const YamlReader pd = root.child("pd");
  pd.onlyKeys({"kp_nm_per_rad", "kd_nms_per_rad", "rotor_inertia_kgm2", "feedforward",
               "velocity_filter_hz"});
  const size_t n = robot.dof();
  JointPdConfig c;
  c.kp = pd.numbers("kp_nm_per_rad", n, 0.0, 1e6);
  c.kd = pd.numbers("kd_nms_per_rad", n, 0.0, 1e5);
  c.rotor = pd.has("rotor_inertia_kgm2") ? pd.numbers("rotor_inertia_kgm2", n, 0.0, 1.0)
                                         : std::vector<double>(n, 0.0);
  const std::string ff = pd.text("feedforward", "gravity");
  using F = JointPdConfig::Feedforward;
  if (ff == "none") {
    c.feedforward = F::kNone;
  } else if (ff == "gravity") {
    c.feedforward = F::kGravity;
  } else if (ff == "dynamics") {
    c.feedforward = F::kDynamics;
  } else {
    pd.fail("feedforward", "must be none, gravity or dynamics, not '" + ff + "'");
  }
  c.velocity_filter_hz = pd.number("velocity_filter_hz", 0.1, 1e4, c.velocity_filter_hz);
  return [c](const LawSetup& s) { return std::make_unique<JointPdLaw>(c, s); };
}

}  // namespace hil::ctl
