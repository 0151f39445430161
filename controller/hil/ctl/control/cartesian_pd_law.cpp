#include "hil/ctl/control/cartesian_pd_law.h"

namespace hil::ctl {

CartesianPdLaw::CartesianPdLaw(const CartesianPdConfig& c, const LawSetup& s)
    : pd_(c, s.model, s.period_s), torque_(JointVector::Zero(s.model.dof())) {
  signals_.names = {"x_fk", "y_fk", "z_fk"};
  signals_.units = {"m", "m", "m"};
}

void CartesianPdLaw::reset(const Measurement& m) {
  pd_.reset(m.q_motor);
  torque_.setZero(m.q_motor.size());
}

const JointVector& CartesianPdLaw::update(const CycleInput& in) {
  const Eigen::Vector3d& f = pd_.force(in.measured.q_motor, in.ref);
  torque_ = pd_.jacobian().transpose() * f;
  for (int k = 0; k < 3; ++k) signals_.values[static_cast<size_t>(k)] = pd_.position()(k);
  return torque_;
}

LawBuilder readCartesianPdLaw(const YamlReader& root, const RobotDescription&) {
  const CartesianPdConfig c = readCartesianPd(root.child("cartesian_pd"));
  return [c](const LawSetup& s) { return std::make_unique<CartesianPdLaw>(c, s); };
}

}  // namespace hil::ctl
