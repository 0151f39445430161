#pragma once
// The DOB-DPF paper's disturbance observer (eq. 1), per joint on the motor encoders:
//   T_d = Q(s) [ T_com - J(q) qdd - C(q, qd) qd - G(q) ]
// with J, C, G from the controller's own nominal model plus the reflected rotor inertia
// (the encoders see the motor, which the command torque accelerates too), q, qd, qdd by
// central differences of the encoder angles, and Q a second-order Butterworth low-pass.
#include <vector>

#include "hil/model/joint_vector.h"
#include "hil/model/rigid_body_model.h"
#include "hil/util/biquad.h"

namespace hil::ctl {

class DisturbanceObserver {
 public:
  DisturbanceObserver(const RigidBodyModel& model, std::vector<double> reflected_rotor_inertia,
                      double q_cutoff_hz, double period_s);
  void reset(const JointVector& q);
  // `torque_command`: the joint torque commanded for the period that has just ended
  // (from the voltage sent); `q`: the encoder joint angles at its end.
  const JointVector& update(const JointVector& torque_command, const JointVector& q);
  const JointVector& estimate() const { return estimate_; }

 private:
  const RigidBodyModel& model_;
  std::vector<double> rotor_;
  double period_;
  Biquad<JointVector> q_filter_;
  JointVector q1_, q2_, previous_command_, estimate_;
};

}  // namespace hil::ctl
