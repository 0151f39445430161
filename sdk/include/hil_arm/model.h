#pragma once
// The arm's rigid-body model from its URDF (recursive Newton-Euler on the nominal
// description, as a real controller has it: the emulator's as-built deviations are not in
// it): forward kinematics, the flange Jacobian, M(q), bias forces and gravity, for a
// computed-torque or impedance controller. Fixed-size results: no call allocates.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "hil_arm/types.h"

namespace hil_arm {

//! The flange's geometric Jacobian in the base frame, a column per joint: rows 0-2 the
//! flange origin's linear velocity [m/s per rad/s], rows 3-5 its angular velocity
//! [rad/s per rad/s].
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxJoints>;
//! The joint-space inertia matrix M(q) [kg m^2].
using MassMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxJoints>;

class Model {
 public:
  //! The chain of revolute joints of the URDF at `urdf_path`, ending in a link named
  //! `flange`; `gravity` in the base frame [m/s^2]. Throws std::runtime_error naming the
  //! file and the element that is wrong.
  explicit Model(const std::string& urdf_path,
                 const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));
  ~Model();
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  int dof() const;
  const std::vector<std::string>& jointNames() const;
  //! The flange pose in the base frame at joint angles `q` [rad]; translation [m].
  Eigen::Isometry3d flangePose(const JointVector& q) const;
  //! The URDF frame of link `link` (0-based: the link joint `link` moves) at `q`.
  Eigen::Isometry3d linkPose(const JointVector& q, int link) const;
  Jacobian jacobian(const JointVector& q) const;
  MassMatrix massMatrix(const JointVector& q) const;
  //! C(q, qd) qd + G(q) [N m].
  JointVector biasForces(const JointVector& q, const JointVector& qd) const;
  //! G(q): the torque that holds the arm still against gravity [N m].
  JointVector gravity(const JointVector& q) const;
  //! M(q) qdd + C(q, qd) qd + G(q) [N m].
  JointVector inverseDynamics(const JointVector& q, const JointVector& qd,
                              const JointVector& qdd) const;
  //! The URDF's joint limits [rad].
  const JointVector& lowerLimits() const;
  const JointVector& upperLimits() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil_arm
