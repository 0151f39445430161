#pragma once
// The velocity update of one substep for the rigid joints of a chain: their armature
// B = N^2 J_m, implicit viscous friction, Coulomb friction and holding brakes, on top of
// the articulated-body step of the link side, which knows none of them.
//
// Why this way: btMultiBody has no armature term, and adding the rotor to the child
// link's inertia is wrong (it changes the parents' entries of M too). The exact solution
// of (M + B) qdd = tau - C - G is Bullet's free acceleration a0 = M^-1 (tau - C - G)
// corrected by impulses p on the rigid joints S: v_new = v + h a0 + W_:S p, W = M^-1,
// whose columns at S cost one calcAccelerationDeltasMultiDof each (cheap for n <= 8).
// On S, with E = W_SS^-1 and du = v_new_S - v_S:
//   (E + B + h D) du = h (E a0_S - D v_S) + p_f,
// p_f the friction and brake impulse: |p_f,i| <= h tau_c,i (unbounded for a brake), and
// zero velocity while inside that bound. Gauss-Seidel sweeps solve this small convex
// problem (each joint a stick/slip as in motor_side.h, so sticking is exactly zero); an
// exact solve on the active set they found removes their residual. Solving for du, not
// v_new, keeps qdd = du / h free of the cancellation in v_new - v.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>

#include "hil/emu/plant/plant_state.h"

namespace hil::emu {

struct RigidJointStep {
  int joints = 0;                       // n: joints in the chain
  int rigid = 0;                        // r: rigid joints among them
  double substep = 0.0;                 // h, s
  std::array<int, kMaxJoints> index{};  // the rigid joints, ascending
  // Column c: M^-1 e_index[c] (rows 0..n-1), rad/s^2 per N m.
  Eigen::Matrix<double, kMaxJoints, kMaxJoints> minv_columns;
  JointArray v{};   // joint velocities at the substep's start, rad/s
  JointArray a0{};  // Bullet's accelerations without armature and friction, rad/s^2
  // Per rigid joint c (in the order of `index`):
  std::array<double, kMaxJoints> armature{};   // B, kg m^2
  std::array<double, kMaxJoints> viscous_h{};  // h D, kg m^2
  std::array<double, kMaxJoints> coulomb_h{};  // h tau_c, N m s
  std::array<bool, kMaxJoints> brake{};        // held at zero velocity
};

class RigidJointSolver {
 public:
  // Every joint's velocity at the substep's end and the acceleration that took it there;
  // allocates nothing.
  void solve(const RigidJointStep& step, JointArray& v_new, JointArray& qdd);
  // The impulse rigid joint c (in the order of `index`) took from its rotor, friction and
  // brake in the last solve, N m s: its drive train's torque on the link is the motor's
  // through the gear plus this over h.
  double impulse(int c) const { return scratch_(c); }

 private:
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
  double relax(const RigidJointStep& step, int c) const;
  void sweep(const RigidJointStep& step);
  void polish(const RigidJointStep& step);

  // Scratch, sized for kMaxJoints so that nothing is allocated.
  Matrix effective_mass_;  // E = W_SS^-1
  Matrix k_;               // E + B + h D
  Vector v_s_;             // v on S
  Vector a0_s_;            // a0 on S
  Vector g_;               // h (E a0_S - D v_S)
  Vector du_, scratch_;    // scratch_: the polish's solution, then the impulses
  Matrix sub_;             // W_SS, then the free joints' block of k_
  Vector sub_b_;
  std::array<int, kMaxJoints> free_{};  // the joints that slide
  Eigen::LLT<Matrix> llt_;
};

}  // namespace hil::emu
