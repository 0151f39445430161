#include "hil/emu/plant/rigid_joints.h"

#include <algorithm>
#include <cmath>

namespace hil::emu {
namespace {

// Sweeps stop when no velocity moves by more than this (relative, rad/s); the cap only
// bounds the work on an ill-conditioned chain, the polish then makes the result exact.
constexpr double kSweepTolerance = 1e-14;
constexpr int kMaxSweeps = 64;

}  // namespace

void RigidJointSolver::solve(const RigidJointStep& step, JointArray& v_new, JointArray& qdd) {
  const int r = step.rigid;
  const double h = step.substep;
  // W_SS is symmetric in exact arithmetic; its two triangles differ by rounding only.
  sub_.resize(r, r);
  for (int a = 0; a < r; ++a) {
    for (int c = 0; c < r; ++c) {
      sub_(a, c) =
          0.5 * (step.minv_columns(step.index[a], c) + step.minv_columns(step.index[c], a));
    }
  }
  llt_.compute(sub_);
  effective_mass_ = llt_.solve(Matrix::Identity(r, r));
  k_ = effective_mass_;
  a0_s_.resize(r);
  v_s_.resize(r);
  bool constrained = false;
  for (int c = 0; c < r; ++c) {
    const auto j = static_cast<size_t>(step.index[c]);
    const auto u = static_cast<size_t>(c);
    k_(c, c) += step.armature[u] + step.viscous_h[u];
    a0_s_(c) = step.a0[j];
    v_s_(c) = step.v[j];
    constrained = constrained || step.brake[u] || step.coulomb_h[u] > 0.0;
  }
  g_ = h * (effective_mass_ * a0_s_);
  for (int c = 0; c < r; ++c) g_(c) -= step.viscous_h[static_cast<size_t>(c)] * v_s_(c);
  llt_.compute(k_);
  du_ = llt_.solve(g_);  // no friction, no brake: the exact answer
  if (constrained) {
    sweep(step);
    polish(step);
  }
  // The impulses that give the rigid joints du; they move the others too.
  scratch_ = effective_mass_ * (du_ - h * a0_s_);
  for (int i = 0; i < step.joints; ++i) {
    const auto k = static_cast<size_t>(i);
    double correction = 0.0;
    for (int c = 0; c < r; ++c) correction += step.minv_columns(i, c) * scratch_(c);
    qdd[k] = step.a0[k] + correction / h;
    v_new[k] = step.v[k] + qdd[k] * h;
  }
  for (int c = 0; c < r; ++c) {
    const auto k = static_cast<size_t>(step.index[c]);
    qdd[k] = du_(c) / h;
    v_new[k] = step.v[k] + du_(c);  // exactly 0 where it sticks: du = -v
  }
}

// The new velocity of rigid joint c with the others' du held: stick/slip as in
// motor_side.h, or held at zero by its brake.
double RigidJointSolver::relax(const RigidJointStep& step, int c) const {
  const auto u = static_cast<size_t>(c);
  if (step.brake[u]) return -v_s_(c);
  double rest = g_(c);
  for (int j = 0; j < step.rigid; ++j) {
    if (j != c) rest -= k_(c, j) * du_(j);
  }
  // (E + B + h D)_cc (v_c + du_c) = momentum before friction.
  const double momentum = k_(c, c) * v_s_(c) + rest;
  const double bound = step.coulomb_h[u];
  if (std::abs(momentum) <= bound) return -v_s_(c);
  return (rest - std::copysign(bound, momentum)) / k_(c, c);
}

void RigidJointSolver::sweep(const RigidJointStep& step) {
  for (int it = 0; it < kMaxSweeps; ++it) {
    double change = 0.0, scale = 0.0;
    for (int c = 0; c < step.rigid; ++c) {
      const double next = relax(step, c);
      change = std::max(change, std::abs(next - du_(c)));
      scale = std::max(scale, std::abs(next));
      du_(c) = next;
    }
    if (change <= kSweepTolerance * (1.0 + scale)) break;
  }
}

// With the sticking joints and the sliding directions the sweeps found, the problem is
// linear: solve it exactly, and keep it if it is consistent (else the sweeps' answer).
void RigidJointSolver::polish(const RigidJointStep& step) {
  const int r = step.rigid;
  int f = 0;
  for (int c = 0; c < r; ++c) {
    const auto u = static_cast<size_t>(c);
    const bool stuck = step.brake[u] || (step.coulomb_h[u] > 0.0 && v_s_(c) + du_(c) == 0.0);
    if (!stuck) free_[static_cast<size_t>(f++)] = c;
  }
  if (f == 0) return;
  sub_.resize(f, f);
  sub_b_.resize(f);
  for (int a = 0; a < f; ++a) {
    const int c = free_[static_cast<size_t>(a)];
    for (int d = 0; d < f; ++d) sub_(a, d) = k_(c, free_[static_cast<size_t>(d)]);
    double rest = g_(c);
    for (int j = 0; j < r; ++j) {
      if (std::find(free_.begin(), free_.begin() + f, j) == free_.begin() + f)
        rest -= k_(c, j) * du_(j);
    }
    const double bound = step.coulomb_h[static_cast<size_t>(c)];
    sub_b_(a) = rest - (bound > 0.0 ? std::copysign(bound, v_s_(c) + du_(c)) : 0.0);
  }
  llt_.compute(sub_);
  scratch_ = llt_.solve(sub_b_);
  for (int a = 0; a < f; ++a) {
    const int c = free_[static_cast<size_t>(a)];
    const bool same_way = (v_s_(c) + scratch_(a)) * (v_s_(c) + du_(c)) >= 0.0;
    if (step.coulomb_h[static_cast<size_t>(c)] > 0.0 && !same_way) return;
  }
  const Vector sweeps = du_;
  for (int a = 0; a < f; ++a) du_(free_[static_cast<size_t>(a)]) = scratch_(a);
  for (int c = 0; c < r; ++c) {
    const auto u = static_cast<size_t>(c);
    const bool held = !step.brake[u] && step.coulomb_h[u] > 0.0 && v_s_(c) + du_(c) == 0.0;
    if (held && relax(step, c) != -v_s_(c)) {
      du_ = sweeps;  // a sticking joint would slip: the active set was wrong
      return;
    }
  }
}

}  // namespace hil::emu
