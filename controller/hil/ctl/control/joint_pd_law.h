#pragma once
// `law: joint-pd` - a joint-space PD on the motor encoders with model feedforward, for
// any arm: tau = Kp (q_ref - q) + Kd (qd_ref - qd) + ff, ff the nominal gravity torque
// G(q_ref) or the whole rigid-body torque M(q_ref) qdd_ref + C qd_ref + G plus the
// reflected rotor inertia N^2 J_m qdd_ref. qd is the backward difference of the encoder
// angles through a first-order low-pass.
#include <vector>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/filtered_difference.h"
#include "hil/util/yaml_reader.h"

namespace hil::ctl {

struct JointPdConfig {
  std::vector<double> kp, kd;  // N m / rad, N m s / rad, per joint
  std::vector<double> rotor;   // kg m^2 at the motor shaft, per joint (dynamics feedforward)
  enum class Feedforward { kNone, kGravity, kDynamics } feedforward = Feedforward::kGravity;
  double velocity_filter_hz = 100.0;
};

class JointPdLaw : public ControlLaw {
 public:
  JointPdLaw(const JointPdConfig& config, const LawSetup& setup);
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;

 private:
  JointPdConfig config_;
  const RigidBodyModel& model_;
  std::vector<double> gears_;
  FilteredDifference<JointVector> velocity_;
  JointVector torque_;
};

LawBuilder readJointPdLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
