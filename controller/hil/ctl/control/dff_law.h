#pragma once
// `law: dff` - the DFF paper's dynamic feedforward (seed 001, section Dynamic Feed Forward
// (DFF) Controller, eqs. 18-20; they are missing from the text, our reconstruction is Craig's
// section 10.8 form): the nominal model on the desired
// path only, tau_ff(k) = M(q_d) qdd_d + V(q_d, qd_d) + G(q_d), computed in the cycle from
// the desired sample (as the table the paper computes before the motion would give it,
// without a table that grows with the program), plus a joint PD in torque units,
// tau = tau_ff(k) + Kp~ E + Kv~ E'. Its gains are the servo's critically damped at each
// joint's largest nominal inertia along the path: Kp~_j = D_j omega^2, Kv~_j = 2 zeta
// omega D_j, D_j = max over the path of M_jj(q_d) (our choice, per joint). With
// `dff: {servo: mass_matrix}` the variant other texts also call feedforward: the PD
// scaled by the nominal mass matrix on the desired path, tau = M(q_d) (qdd_d + Kv E' +
// Kp E) + V(q_d, qd_d) + G(q_d): CTC's gains on the desired state, not the measured one.
#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/joint_servo.h"

namespace hil::ctl {

// How DFF's PD is scaled: by each joint's peak nominal inertia (eq. 20's constant
// diagonal gains), or by M(q_d), the variant.
enum class DffServo { kPeakInertia, kMassMatrix };

class DffLaw : public ControlLaw {
 public:
  DffLaw(const JointServoConfig& config, DffServo servo, const LawSetup& setup);
  void prepare(const Plan& plan) override;
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;
  LawReport report() const override;
  // tau_ff for a desired sample: the paper's table entry.
  JointVector feedforward(const ReferenceSample& r) const;
  const JointVector& inertia() const { return d_max_; }

 private:
  JointServoConfig config_;
  DffServo servo_;
  const RigidBodyModel& model_;
  EncoderVelocity velocity_;
  JointVector d_max_, a_, torque_;
};

LawBuilder readDffLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
