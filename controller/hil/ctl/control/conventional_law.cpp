#include "hil/ctl/control/conventional_law.h"

namespace hil::ctl {

ConventionalLaw::ConventionalLaw(const SemiClosedLoopConfig& c, const LawSetup& s)
    : config_(c),
      model_(s.model),
      loop_(s.model, c.gains, gearRatios(s.drive), c.options, s.period_s) {}

JointVector ConventionalLaw::linkAngles(const Measurement& m) const {
  return deflectedLinkAngles(model_, config_, m.q_motor);
}

const JointVector& ConventionalLaw::update(const CycleInput& in) {
  return loop_.update({&in.ref.q, &in.ref.qd, &in.ref.qdd}, in.measured.q_motor);
}

LawBuilder readConventionalLaw(const YamlReader& root, const RobotDescription& robot) {
  const SemiClosedLoopConfig c = readSemiClosedLoop(root, robot.dof());
  return [c](const LawSetup& s) { return std::make_unique<ConventionalLaw>(c, s); };
}

}  // namespace hil::ctl
