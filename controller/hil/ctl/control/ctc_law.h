#pragma once
// `law: ctc` - the DFF paper's computed-torque control (seed 001, section Computed Torque
// Controller, eqs. 10-17; eqs. 11-15 are missing from the text, reconstructed by us from it
// and its Fig. 6): tau = M(q) (qdd_d + Kv E' + Kp E) + V(q, q') + G(q),
// the nominal model at the measured state, E = q_d - q; one Newton-Euler pass with the
// commanded acceleration does it all (RNEA(q, q', a) = M a + V + G). The model is the
// URDF's, without the motors' rotor inertia or the reducers' friction. With
// `ctc: {compute_delay_samples: 1}` each torque goes out one period after the measurement
// it was computed from (seed 001 computes CTC online, in an m-file, where DFF reads a
// table: a sample of compute time is our reading of "online"; CTC only).
#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/joint_servo.h"

namespace hil::ctl {

class CtcLaw : public ControlLaw {
 public:
  CtcLaw(const JointServoConfig& config, int compute_delay_samples, const LawSetup& setup);
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;

 private:
  JointServoConfig config_;
  const RigidBodyModel& model_;
  EncoderVelocity velocity_;
  int delay_;                          // 0 or 1 sample of compute time
  bool fresh_ = true;                  // no sample since reset
  JointVector a_, torque_, computed_;  // computed_: this sample's, sent at the next
};

LawBuilder readCtcLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
