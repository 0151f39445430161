#pragma once
// `law: tracker-dpf` - the DPF law of eq. 2 fed by tracker T1 (the DOB-DPF paper's
// Fig. 1c): the loop's input gets the gap low-passed with time constant tau.
#include "hil/ctl/control/dual_position_feedback.h"
#include "hil/ctl/control/tracker_fed_law.h"

namespace hil::ctl {

class TrackerDpfLaw : public TrackerFedLaw {
 public:
  TrackerDpfLaw(const TrackerFedConfig& config, double tau_s, const LawSetup& setup)
      : TrackerFedLaw(config, setup, "DPF"), dpf_(setup.model.dof(), tau_s, setup.period_s) {}

 private:
  const JointVector& correction(const JointVector& gap) override { return dpf_.update(gap); }
  void resetCorrection(const JointVector& gap) override { dpf_.reset(gap); }
  DualPositionFeedback dpf_;
};

inline LawBuilder readTrackerDpfLaw(const YamlReader& root, const RobotDescription& robot) {
  const TrackerFedConfig c = readTrackerFed(root, robot);
  double cutoff_unused = 20.0, tau = 0.05;
  readDob(root, cutoff_unused, tau);
  return [c, tau](const LawSetup& s) { return std::make_unique<TrackerDpfLaw>(c, tau, s); };
}

}  // namespace hil::ctl
