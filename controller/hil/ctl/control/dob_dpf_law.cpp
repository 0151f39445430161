#include "hil/ctl/control/dob_dpf_law.h"

namespace hil::ctl {
namespace {

// The DOB sees the motor, which the command torque accelerates too: the reflected rotor
// inertia N^2 J_m joins the link's.
std::vector<double> reflectedRotorInertia(const SemiClosedLoopConfig& c, const HandshakeInfo& d) {
  std::vector<double> rotor;
  for (size_t i = 0; i < c.gains.size(); ++i) {
    const double n = d.joints[i].gear_ratio;
    rotor.push_back(c.gains[i].rotor_inertia * n * n);
  }
  return rotor;
}

}  // namespace

DobDpfLaw::DobDpfLaw(const DobDpfConfig& c, const LawSetup& s)
    : config_(c),
      model_(s.model),
      loop_(s.model, c.loop.gains, gearRatios(s.drive), c.loop.options, s.period_s),
      dob_(s.model, reflectedRotorInertia(c.loop, s.drive), c.dob_cutoff_hz, s.period_s),
      dpf_(s.model.dof(), c.dpf_tau_s, s.period_s),
      deflection_(JointVector::Zero(s.model.dof())) {}

JointVector DobDpfLaw::linkAngles(const Measurement& m) const {
  return deflectedLinkAngles(model_, config_.loop, m.q_motor);
}

void DobDpfLaw::reset(const Measurement& m) {
  loop_.reset(m.q_motor);
  dob_.reset(m.q_motor);
}

const JointVector& DobDpfLaw::update(const CycleInput& in) {
  const JointVector& q_m = in.measured.q_motor;
  const JointVector& t_d = dob_.update(in.torque_applied, q_m);
  for (int i = 0; i < q_m.size(); ++i) {
    deflection_(i) = t_d(i) / config_.loop.gains[static_cast<size_t>(i)].stiffness;
  }
  const JointVector& correction = dpf_.update(deflection_);
  return loop_.update({&in.ref.q, &in.ref.qd, &in.ref.qdd}, q_m, &correction);
}

void readDob(const YamlReader& root, double& cutoff_hz, double& tau_s) {
  if (root.has("dob")) {
    const YamlReader dob = root.child("dob");
    dob.onlyKeys({"q_cutoff_hz", "dpf_tau_s"});
    cutoff_hz = dob.number("q_cutoff_hz", 0.1, 400.0, cutoff_hz);
    tau_s = dob.number("dpf_tau_s", 1e-4, 1e3, tau_s);
  }
}

LawBuilder readDobDpfLaw(const YamlReader& root, const RobotDescription& robot) {
  DobDpfConfig c;
  c.loop = readSemiClosedLoop(root, robot.dof());
  readDob(root, c.dob_cutoff_hz, c.dpf_tau_s);
  return [c](const LawSetup& s) { return std::make_unique<DobDpfLaw>(c, s); };
}

}  // namespace hil::ctl
