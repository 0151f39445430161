#pragma once
// `law: ctc` - the DFF paper's computed-torque control (seed 001, section Computed Torque
// Controller, eqs. 10-17; eqs. 11-15 are missing from the text, reconstructed by us from it
// and its Fig. 6): tau = M(q) (qdd_d + Kv E' + Kp E) + V(q, q') + G(q),
// the nominal model at the measured state, E = q_d - q; one Newton-Euler pass with the
// commanded acceleration does it all (RNEA(q, q', a) = M a + V + G). The model is the
// URDF's, without the motors' rotor inertia or the reducers' friction.
#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/joint_servo.h"

namespace hil::ctl {

class CtcLaw : public ControlLaw {
 public:
  CtcLaw(const JointServoConfig& config, const LawSetup& setup);
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;

 private:
  JointServoConfig config_;
  const RigidBodyModel& model_;
  EncoderVelocity velocity_;
  JointVector a_, torque_;
};

LawBuilder readCtcLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
