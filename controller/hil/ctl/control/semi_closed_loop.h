#pragma once
// The conventional semi-closed loop of the DOB-DPF paper (Fig. 1a), per joint on the
// motor encoder: a P position loop and a PI velocity loop, with the feedforward module
// of the conventional controller: rigid-body torque (self-weight, Coriolis, centrifugal
// and inertia) from the controller's own nominal model, and the predictable deflection
// of the joints under self-weight (G(q)/k, the paper's intro and ref. [4]) added to the
// motor position target. A payload is unknown to it: its sag is what DOB-DPF removes.
#include <vector>

#include "hil/model/joint_vector.h"
#include "hil/model/rigid_body_model.h"

namespace hil::ctl {

struct JointGains {
  double kp = 30.0;                // 1/s, position loop
  double kv = 100.0;               // N m s/rad, velocity loop proportional
  double ki = 1000.0;              // N m/rad, velocity loop integral
  double integrator_limit = 50.0;  // N m
  double stiffness = 1e4;          // N m/rad, the controller's figure for the joint
  double rotor_inertia = 0.0;      // kg m^2 at the motor shaft (data sheet)
};

struct SemiClosedLoopOptions {
  bool dynamics_feedforward = true;
  bool deflection_compensation = true;
  bool velocity_feedforward = true;
  double velocity_filter_hz = 200.0;
};

struct JointReference {
  const JointVector* q;
  const JointVector* qd;
  const JointVector* qdd;
};

class SemiClosedLoop {
 public:
  SemiClosedLoop(const RigidBodyModel& model, std::vector<JointGains> gains,
                 std::vector<double> gear_ratios, SemiClosedLoopOptions options, double period_s);
  void reset(const JointVector& q_motor);
  // Joint torque command (joint side, N m) for this period. `position_correction`, when
  // given, is added to the position loop's input (the DPF law's filtered gap).
  const JointVector& update(const JointReference& ref, const JointVector& q_motor,
                            const JointVector* position_correction = nullptr);
  const JointVector& velocity() const { return velocity_; }

 private:
  const RigidBodyModel& model_;
  std::vector<JointGains> gains_;
  std::vector<double> gear_;
  SemiClosedLoopOptions opt_;
  double period_;
  double filter_alpha_;
  JointVector q_prev_, velocity_, integrator_, torque_;
};

}  // namespace hil::ctl
