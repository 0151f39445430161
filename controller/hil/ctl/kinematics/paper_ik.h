#pragma once
// Forward kinematics from a classic Denavit-Hartenberg table, and the DOB-DPF paper's
// analytic inverse kinematics (eqs. 3-9) for its 5-DOF arm.
#include <Eigen/Geometry>
#include <vector>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/model/joint_vector.h"

namespace hil::ctl {

// T_i = Rz(q_i + theta_offset) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double d = 0.0;
  double a = 0.0;
  double alpha = 0.0;
  double theta_offset = 0.0;
};

class DhKinematics {
 public:
  // `tool` is the fixed transform from the last DH frame to the flange.
  DhKinematics(std::vector<DhRow> rows, const Eigen::Isometry3d& tool);
  int dof() const { return static_cast<int>(rows_.size()); }
  Eigen::Isometry3d forward(const JointVector& q) const;
  const std::vector<DhRow>& rows() const { return rows_; }

 private:
  std::vector<DhRow> rows_;
  Eigen::Isometry3d tool_;
};

// The paper's interpolator (eqs. 3-9) for an arm whose DH table has the layout
//   1: (D1, 0, +90)  2: (-D2, A2, 0)  3: (0, A3, +90)  4: (D4, 0, -90)  5: (0, D6, 0)
// with the flange z along the tool. Differences from the printed equations:
//  - eq. 5's denominator is 2 d A2 (law of cosines; the print's 2 d L3 is a typo);
//  - eq. 3 is applied to the wrist centre P - D6 V rather than to the tool point, which
//    is the same for the paper's tool-down moves and exact for any tool direction;
//  - eq. 7's acos gives |theta4|; its sign is taken from (Y1 x Z5) . X3.
// Every angle is checked against forward kinematics in the tests.
class PaperIk : public InverseKinematics {
 public:
  // Throws std::invalid_argument unless the table has the layout above.
  explicit PaperIk(const DhKinematics& kinematics);
  int dof() const override { return 5; }
  Eigen::Isometry3d forward(const JointVector& q) const override { return kin_.forward(q); }
  // The closed form has one branch here: the seed is not needed.
  IkStatus solve(const CartesianTarget& target, const JointVector& seed,
                 JointVector& q) const override;
  // Joint angles that put the flange at `position` with its z axis along `tool_dir`.
  IkStatus solve(const Eigen::Vector3d& position, const Eigen::Vector3d& tool_dir,
                 JointVector& q) const;

 private:
  DhKinematics kin_;
  double d1_, d2_, a2_, a3_, d4_, d6_;
};

}  // namespace hil::ctl
