#pragma once
// The controller's own rigid-body model of the arm, built from the URDF: recursive
// Newton-Euler inverse dynamics, tau = J(q) qdd + C(q, qd) qd + G(q). It is the nominal
// description: the emulator's as-built deviations are unknown to it, as on a real arm.
#include <Eigen/Geometry>
#include <array>

#include "hil/model/joint_vector.h"
#include "hil/robot/robot_description.h"

namespace hil {

// The flange's geometric Jacobian in the robot base frame, one column per joint: rows 0-2
// the flange origin's linear velocity [m/s per rad/s], rows 3-5 its angular velocity
// [rad/s per rad/s]. Fixed maximum size, so it lives on the stack.
using FlangeJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxJoints>;
// Its first three rows: the flange origin's linear velocity per joint rate.
using TranslationJacobian =
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxJoints>;

class RigidBodyModel {
 public:
  explicit RigidBodyModel(const RobotDescription& description,
                          const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));

  int dof() const { return dof_; }
  JointVector inverseDynamics(const JointVector& q, const JointVector& qd,
                              const JointVector& qdd) const;
  JointVector gravityTorque(const JointVector& q) const;
  //! The flange pose in the robot base frame at joint angles q [rad].
  Eigen::Isometry3d flangePose(const JointVector& q) const;
  //! The URDF frame of link `link` (0-based: the one joint `link` moves) at q.
  Eigen::Isometry3d linkPose(const JointVector& q, int link) const;
  const Eigen::Vector3d& gravity() const { return gravity_; }
  //! The flange's geometric Jacobian at q, in the base frame.
  FlangeJacobian flangeJacobian(const JointVector& q) const;
  //! Pose and Jacobian from one pass over the chain (what an IK iteration needs).
  Eigen::Isometry3d flangePose(const JointVector& q, FlangeJacobian& jacobian) const;
  //! The URDF's joint limits. Unit: [rad].
  const JointVector& lowerLimits() const { return lower_; }
  const JointVector& upperLimits() const { return upper_; }
  //! Sum of the distances from joint to joint and on to the flange: the flange is never
  //! farther than this from joint 1. Unit: [m].
  double reach() const;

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
  JointVector lower_, upper_;
};

}  // namespace hil
