#pragma once
// Kinematics as the planner and the tracker-fed laws use it: the flange pose at joint
// angles, and joint angles for a Cartesian target. The DOB-DPF paper's closed form
// (eqs. 3-9) is one implementation, a damped-least-squares solver on the URDF chain
// another; the robot's controller config chooses (kinematics: solver:).
#include <Eigen/Geometry>

#include "hil/model/joint_vector.h"

namespace hil::ctl {

enum class IkStatus { kOk, kOutOfReach, kSingular, kNoConvergence };

// Where the flange should be (robot base frame, m) and, for a solver whose task includes
// it, where its z axis (the tool axis) should point (unit vector, robot base frame).
struct CartesianTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool_direction = Eigen::Vector3d(0.0, 0.0, -1.0);
};

class InverseKinematics {
 public:
  virtual ~InverseKinematics() = default;
  virtual int dof() const = 0;
  // The flange pose at joint angles q: the kinematics this solver inverts.
  virtual Eigen::Isometry3d forward(const JointVector& q) const = 0;
  // Joint angles that put the flange on `target`. `seed` is where a numeric solver
  // starts (it stays on the seed's branch); a closed form may ignore it. Must not
  // allocate: the tracker-fed laws call it in the cycle.
  virtual IkStatus solve(const CartesianTarget& target, const JointVector& seed,
                         JointVector& q) const = 0;
};

}  // namespace hil::ctl
