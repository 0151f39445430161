#include "hil/ctl/control/cartesian_pd.h"

namespace hil::ctl {

CartesianPd::CartesianPd(const CartesianPdConfig& c, const RigidBodyModel& model, double period)
    : config_(c), model_(model), velocity_(c.velocity_filter_hz, period) {
  reset(JointVector::Zero(model.dof()));
}

void CartesianPd::reset(const JointVector& q) {
  x_ = model_.flangePose(q, full_).translation();
  jacobian_ = full_.topRows<3>();
  velocity_.reset(x_);
  force_.setZero();
}

const Eigen::Vector3d& CartesianPd::force(const JointVector& q, const ReferenceSample& ref) {
  x_ = model_.flangePose(q, full_).translation();
  jacobian_ = full_.topRows<3>();
  const Eigen::Vector3d& xd = velocity_.update(x_);
  force_ = config_.kp.cwiseProduct(ref.cartesian - x_) +
           config_.kd.cwiseProduct(ref.cartesian_velocity - xd);
  return force_;
}

CartesianPdConfig readCartesianPd(const YamlReader& b) {
  b.onlyKeys({"kp_n_per_m", "kd_ns_per_m", "velocity_filter_hz"});
  CartesianPdConfig c;
  const auto kp = b.numbers("kp_n_per_m", 3, 0.0, 1e7);
  const auto kd = b.numbers("kd_ns_per_m", 3, 0.0, 1e6);
  c.kp = {kp[0], kp[1], kp[2]};
  c.kd = {kd[0], kd[1], kd[2]};
  c.velocity_filter_hz = b.number("velocity_filter_hz", 0.0, 1e4, 0.0);
  return c;
}

}  // namespace hil::ctl
