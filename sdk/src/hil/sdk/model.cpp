#include "hil_arm/model.h"

#include "hil/model/rigid_body_model.h"
#include "hil/robot/robot_description.h"

namespace hil_arm {

struct Model::Impl {
  Impl(const std::string& path, const Eigen::Vector3d& g)
      : description(hil::loadRobotDescription(path)), model(description, g) {
    for (const auto& j : description.joints) names.push_back(j.name);
  }
  hil::RobotDescription description;
  hil::RigidBodyModel model;
  std::vector<std::string> names;
};

Model::Model(const std::string& urdf_path, const Eigen::Vector3d& gravity)
    : impl_(std::make_unique<Impl>(urdf_path, gravity)) {}
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

int Model::dof() const {
  return impl_->model.dof();
}
const std::vector<std::string>& Model::jointNames() const {
  return impl_->names;
}
Eigen::Isometry3d Model::flangePose(const JointVector& q) const {
  return impl_->model.flangePose(q);
}
Eigen::Isometry3d Model::linkPose(const JointVector& q, int link) const {
  return impl_->model.linkPose(q, link);
}
Jacobian Model::jacobian(const JointVector& q) const {
  return impl_->model.flangeJacobian(q);
}

// Column i of M(q) is the torque of a unit acceleration of joint i at rest, less gravity's.
MassMatrix Model::massMatrix(const JointVector& q) const {
  const int n = dof();
  const JointVector zero = JointVector::Zero(n);
  const JointVector g = impl_->model.inverseDynamics(q, zero, zero);
  MassMatrix m(n, n);
  JointVector unit = zero;
  for (int i = 0; i < n; ++i) {
    unit(i) = 1.0;
    m.col(i) = impl_->model.inverseDynamics(q, zero, unit) - g;
    unit(i) = 0.0;
  }
  return m;
}

JointVector Model::biasForces(const JointVector& q, const JointVector& qd) const {
  return impl_->model.inverseDynamics(q, qd, JointVector::Zero(dof()));
}
JointVector Model::gravity(const JointVector& q) const {
  return impl_->model.gravityTorque(q);
}
JointVector Model::inverseDynamics(const JointVector& q, const JointVector& qd,
                                   const JointVector& qdd) const {
  return impl_->model.inverseDynamics(q, qd, qdd);
}
const JointVector& Model::lowerLimits() const {
  return impl_->model.lowerLimits();
}
const JointVector& Model::upperLimits() const {
  return impl_->model.upperLimits();
}

}  // namespace hil_arm
