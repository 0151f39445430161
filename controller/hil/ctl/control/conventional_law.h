#pragma once
// `law: conventional` - the DOB-DPF paper's conventional controller (Fig. 1a): the
// semi-closed loop with feedforward, on the motor encoders alone.
#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/semi_closed_loop_config.h"

namespace hil::ctl {

class ConventionalLaw : public ControlLaw {
 public:
  ConventionalLaw(const SemiClosedLoopConfig& config, const LawSetup& setup);
  JointVector linkAngles(const Measurement& m) const override;
  void reset(const Measurement& m) override { loop_.reset(m.q_motor); }
  const JointVector& update(const CycleInput& in) override;

 private:
  SemiClosedLoopConfig config_;
  const RigidBodyModel& model_;
  SemiClosedLoop loop_;
};

LawBuilder readConventionalLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
