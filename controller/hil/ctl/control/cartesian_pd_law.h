#pragma once
// `law: cartesian-pd` - the ABDOB paper's model-free Cartesian PD (Fig. 1):
// tau = J^T (Kp e + Kd e'), for any arm whose flange position the PD can hold.
#include "hil/ctl/control/cartesian_pd.h"
#include "hil/ctl/control/control_law.h"

namespace hil::ctl {

class CartesianPdLaw : public ControlLaw {
 public:
  CartesianPdLaw(const CartesianPdConfig& config, const LawSetup& setup);
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;
  const LawSignals* signals() const override { return &signals_; }

 private:
  CartesianPd pd_;
  JointVector torque_;
  LawSignals signals_;  // x_fk, y_fk, z_fk: where the encoders put the flange
};

LawBuilder readCartesianPdLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
