#include "hil/ctl/control/cartesian_pd.h"

#include <cmath>

namespace hil::ctl {

CartesianPd::CartesianPd(const CartesianPdConfig& c, const RigidBodyModel& model, double period)
    : config_(c),
      model_(model),
      period_(period),
      alpha_(c.velocity_filter_hz > 0.0
                 ? 1.0 - std::exp(-2.0 * M_PI * c.velocity_filter_hz * period)
                 : 1.0) {
  reset(JointVector::Zero(model.dof()));
}

void CartesianPd::reset(const JointVector& q) {
  x_ = x_prev_ = model_.flangePose(q, full_).translation();
  jacobian_ = full_.topRows<3>();
  velocity_.setZero();
  force_.setZero();
}

const Eigen::Vector3d& CartesianPd::force(const JointVector& q, const ReferenceSample& ref) {
  x_ = model_.flangePose(q, full_).translation();
  jacobian_ = full_.topRows<3>();
  velocity_ += alpha_ * ((x_ - x_prev_) / period_ - velocity_);
  x_prev_ = x_;
  force_ = config_.kp.cwiseProduct(ref.cartesian - x_) +
           config_.kd.cwiseProduct(ref.cartesian_velocity - velocity_);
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
