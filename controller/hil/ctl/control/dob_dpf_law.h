#pragma once
// `law: dob-dpf` - the DOB-DPF paper's controller (Fig. 2): the conventional loops plus
// the DOB of eq. 1, whose disturbance torque over the joint stiffness is the deflection
// the encoders cannot see (x_int - x_ext = T_d / k), fed to the loop through the DPF
// filter of eq. 2. No external sensor.
#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/disturbance_observer.h"
#include "hil/ctl/control/dual_position_feedback.h"
#include "hil/ctl/control/semi_closed_loop_config.h"

namespace hil::ctl {

struct DobDpfConfig {
  SemiClosedLoopConfig loop;
  double dob_cutoff_hz = 20.0;  // Q filter of the DOB
  double dpf_tau_s = 0.05;      // the paper's choice (section 4.1)
};

class DobDpfLaw : public ControlLaw {
 public:
  DobDpfLaw(const DobDpfConfig& config, const LawSetup& setup);
  JointVector linkAngles(const Measurement& m) const override;
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;

 private:
  DobDpfConfig config_;
  const RigidBodyModel& model_;
  SemiClosedLoop loop_;
  DisturbanceObserver dob_;
  DualPositionFeedback dpf_;
  JointVector deflection_;
};

// The `dob:` section: q_cutoff_hz, dpf_tau_s (a tau sweep sets it: --set dob.dpf_tau_s=TAU).
void readDob(const YamlReader& root, double& cutoff_hz, double& tau_s);

LawBuilder readDobDpfLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
