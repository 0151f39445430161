#pragma once
// `law: fully-closed` - the position loop on the joint angles tracker T1 measures, the
// velocity loop on the motor encoders (the DOB-DPF paper's Fig. 1b): the gap unfiltered.
#include "hil/ctl/control/tracker_fed_law.h"

namespace hil::ctl {

class FullyClosedLaw : public TrackerFedLaw {
 public:
  FullyClosedLaw(const TrackerFedConfig& config, const LawSetup& setup)
      : TrackerFedLaw(config, setup, "fully closed loop") {}

 private:
  const JointVector& correction(const JointVector& gap) override { return gap; }
  void resetCorrection(const JointVector&) override {}
};

inline LawBuilder readFullyClosedLaw(const YamlReader& root, const RobotDescription& robot) {
  const TrackerFedConfig c = readTrackerFed(root, robot);
  return [c](const LawSetup& s) { return std::make_unique<FullyClosedLaw>(c, s); };
}

}  // namespace hil::ctl
