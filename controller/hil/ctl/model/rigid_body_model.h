#pragma once
// The controller's own rigid-body model of the arm, built from the URDF: recursive
// Newton-Euler inverse dynamics, tau = J(q) qdd + C(q, qd) qd + G(q). It is the nominal
// description: the emulator's as-built deviations are unknown to it, as on a real arm.
#include <Eigen/Geometry>
#include <array>

#include "hil/ctl/model/joint_vector.h"
#include "hil/robot/robot_description.h"

namespace hil::ctl {

class RigidBodyModel {
 public:
  explicit RigidBodyModel(const RobotDescription& description,
                          const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));

  int dof() const { return dof_; }
  JointVector inverseDynamics(const JointVector& q, const JointVector& qd,
                              const JointVector& qdd) const;
  JointVector gravityTorque(const JointVector& q) const;
  Eigen::Isometry3d flangePose(const JointVector& q) const;

 private:
  struct Link {
    Eigen::Isometry3d origin;  // parent frame -> joint frame
    Eigen::Vector3d axis;
    double mass;
    Eigen::Vector3d com;
    Eigen::Matrix3d inertia;
  };
  int dof_;
  std::array<Link, kMaxJoints> links_{};
  Eigen::Isometry3d flange_;
  Eigen::Vector3d gravity_;
};

}  // namespace hil::ctl
