#include "hil/model/rigid_body_model.h"

#include <stdexcept>

namespace hil {

RigidBodyModel::RigidBodyModel(const RobotDescription& d, const Eigen::Vector3d& gravity)
    : dof_(static_cast<int>(d.dof())), flange_(d.flange), gravity_(gravity) {
  if (dof_ > kMaxJoints) throw std::invalid_argument("too many joints for the controller");
  lower_.resize(dof_);
  upper_.resize(dof_);
  for (int i = 0; i < dof_; ++i) {
    const auto& j = d.joints[static_cast<size_t>(i)];
    const auto& l = d.links[static_cast<size_t>(i)];
    links_[static_cast<size_t>(i)] = {j.origin, j.axis, l.mass, l.com, l.inertia};
    lower_(i) = j.lower;
    upper_(i) = j.upper;
  }
}

JointVector RigidBodyModel::inverseDynamics(const JointVector& q, const JointVector& qd,
                                            const JointVector& qdd) const {
  // Forward pass in world coordinates; the base "accelerates" upwards at -g so that
  // gravity needs no separate term.
  std::array<Eigen::Vector3d, kMaxJoints> p, z, w, dw, rc, f_com, n_com;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Vector3d w_prev = Eigen::Vector3d::Zero(), dw_prev = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev = -gravity_, p_prev = Eigen::Vector3d::Zero();
  for (int i = 0; i < dof_; ++i) {
    const auto k = static_cast<size_t>(i);
    const Link& L = links_[k];
    t = t * L.origin;
    p[k] = t.translation();
    z[k] = t.linear() * L.axis;
    // Acceleration of the joint origin, a point fixed on the parent link.
    const Eigen::Vector3d r = p[k] - p_prev;
    const Eigen::Vector3d a = a_prev + dw_prev.cross(r) + w_prev.cross(w_prev.cross(r));
    w[k] = w_prev + z[k] * qd(i);
    dw[k] = dw_prev + z[k] * qdd(i) + w_prev.cross(z[k] * qd(i));
    t = t * Eigen::AngleAxisd(q(i), L.axis);
    rc[k] = t.linear() * L.com;
    const Eigen::Vector3d a_com = a + dw[k].cross(rc[k]) + w[k].cross(w[k].cross(rc[k]));
    const Eigen::Matrix3d I = t.linear() * L.inertia * t.linear().transpose();
    f_com[k] = L.mass * a_com;
    n_com[k] = I * dw[k] + w[k].cross(I * w[k]);
    w_prev = w[k];
    dw_prev = dw[k];
    a_prev = a;
    p_prev = p[k];
  }
  // Backward pass: force and moment (about the joint origin) that link i's joint carries.
  JointVector tau(dof_);
  Eigen::Vector3d f_next = Eigen::Vector3d::Zero(), n_next = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_next = Eigen::Vector3d::Zero();
  for (int i = dof_ - 1; i >= 0; --i) {
    const auto k = static_cast<size_t>(i);
    const Eigen::Vector3d f = f_com[k] + f_next;
    const Eigen::Vector3d n =
        n_com[k] + n_next + rc[k].cross(f_com[k]) +
        (i + 1 < dof_ ? (p_next - p[k]).cross(f_next) : Eigen::Vector3d::Zero());
    tau(i) = z[k].dot(n);
    f_next = f;
    n_next = n;
    p_next = p[k];
  }
  return tau;
}

JointVector RigidBodyModel::gravityTorque(const JointVector& q) const {
  const JointVector zero = JointVector::Zero(dof_);
  return inverseDynamics(q, zero, zero);
}

Eigen::Isometry3d RigidBodyModel::flangePose(const JointVector& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < dof_; ++i) {
    const Link& L = links_[static_cast<size_t>(i)];
    t = t * L.origin * Eigen::AngleAxisd(q(i), L.axis);
  }
  return t * flange_;
}

Eigen::Isometry3d RigidBodyModel::linkPose(const JointVector& q, int link) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i <= link && i < dof_; ++i) {
    const Link& L = links_[static_cast<size_t>(i)];
    t = t * L.origin * Eigen::AngleAxisd(q(i), L.axis);
  }
  return t;
}

double RigidBodyModel::reach() const {
  double r = flange_.translation().norm();
  for (int i = 1; i < dof_; ++i) r += links_[static_cast<size_t>(i)].origin.translation().norm();
  return r;
}

FlangeJacobian RigidBodyModel::flangeJacobian(const JointVector& q) const {
  FlangeJacobian jacobian;
  flangePose(q, jacobian);
  return jacobian;
}

Eigen::Isometry3d RigidBodyModel::flangePose(const JointVector& q, FlangeJacobian& jacobian) const {
  // Joint i turns everything beyond it about the axis z_i through its origin p_i:
  // v = z_i x (p_flange - p_i), w = z_i per unit rate.
  std::array<Eigen::Vector3d, kMaxJoints> p, z;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < dof_; ++i) {
    const auto k = static_cast<size_t>(i);
    const Link& L = links_[k];
    t = t * L.origin;
    p[k] = t.translation();
    z[k] = t.linear() * L.axis;
    t = t * Eigen::AngleAxisd(q(i), L.axis);
  }
  t = t * flange_;
  jacobian.resize(6, dof_);
  for (int i = 0; i < dof_; ++i) {
    const auto k = static_cast<size_t>(i);
    jacobian.col(i).head<3>() = z[k].cross(t.translation() - p[k]);
    jacobian.col(i).tail<3>() = z[k];
  }
  return t;
}

}  // namespace hil
