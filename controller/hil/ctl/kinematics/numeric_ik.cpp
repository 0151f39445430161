#include "hil/ctl/kinematics/numeric_ik.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hil::ctl {
namespace {

// Position (3) and the two components of the tool-axis turn across the axis (2).
constexpr int kMaxTaskRows = 5;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                 kMaxTaskRows, kMaxJoints>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTaskRows, 1>;
using JointMask = Eigen::Array<bool, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
// One entry per singular value of the task Jacobian, and their right singular vectors.
using ModeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTaskRows, 1>;
using ModeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                 kMaxJoints, kMaxTaskRows>;

// Trust region (Nocedal and Wright, algorithm 4.1): a step is taken when it gains at
// least 10 % of what the linearised task predicts; the radius shrinks to a quarter of the
// step when it gains under 25 %, and doubles (up to max_step_rad) when it gains over
// 75 % on the boundary. Ten shrinks take the radius down by 1e6: a step that small that
// still gains nothing stands at a stationary point.
constexpr double kAcceptRatio = 0.1;
constexpr double kShrinkRatio = 0.25;
constexpr double kGrowRatio = 0.75;
constexpr int kMaxShrinks = 10;
// The undamped step's predicted gain: near a solution nearly all of the error; under
// 0.1 % the error lies across every motion the arm has, at a minimum short of the target
// (or a saddle, see escape()) which a least-squares iteration only creeps towards.
constexpr double kStallFraction = 1e-3;
// Probes out of a stationary point per solve; each must lower the error by this fraction.
constexpr int kMaxEscapes = 3;
constexpr double kEscapeGain = 1e-6;

}  // namespace

struct NumericIk::Residual {
  TaskVector error;     // what is left to go, direction rows scaled by the reach [m]
  TaskMatrix jacobian;  // its rate of change with q, same scaling [m/rad]
  double position_error_m = 0.0;
  double direction_error_rad = 0.0;
};

// The damped least-squares step in the singular basis of the free joints' task
// Jacobian: dq(mu) = sum_i s_i b_i / (s_i^2 + lambda2 + mu) v_i with b = U' e. lambda2 is
// the singularity damping; mu, added to fit the trust region, damps the weakest motions
// most, so the well-predicted part of a step survives a short radius.
struct NumericIk::Step {
  ModeVector sigma, b;
  ModeMatrix v;
  double lambda2 = 0.0;
  JointVector weakest;          // the joint motion the task is least sensitive to (unit)
  double sigma_min_m = 0.0;     // the task's smallest singular value over the free joints
  double predicted_gain = 0.0;  // the fraction of the error dq(0) removes, linearised

  JointVector at(double mu) const {
    ModeVector c(sigma.size());
    for (Eigen::Index i = 0; i < sigma.size(); ++i) {
      const double d = sigma(i) * sigma(i) + lambda2 + mu;
      c(i) = d > 0.0 ? sigma(i) * b(i) / d : 0.0;
    }
    return v * c;
  }
};

std::optional<IkTask> ikTaskFromName(std::string_view name) {
  if (name == "position") return IkTask::kPosition;
  if (name == "position_and_direction") return IkTask::kPositionAndDirection;
  return std::nullopt;
}

NumericIk::NumericIk(const RigidBodyModel& model, IkTask task, const NumericIkOptions& options)
    : model_(model), task_(task), options_(options), reach_m_(model.reach()) {
  const auto& o = options_;
  if (!(o.position_tolerance_m > 0.0) || !(o.direction_tolerance_rad > 0.0) ||
      o.max_iterations < 1 || !(o.max_step_rad > 0.0) || !(o.singular_region > 0.0) ||
      !(o.max_damping > 0.0)) {
    throw std::invalid_argument("NumericIk: tolerances, step, damping and iterations must be > 0");
  }
  if (!(reach_m_ > 0.0)) throw std::invalid_argument("NumericIk: the chain has no length");
}

JointVector NumericIk::project(const JointVector& q) const {
  return q.cwiseMax(model_.lowerLimits()).cwiseMin(model_.upperLimits());
}

bool NumericIk::converged(const Residual& r) const {
  return r.position_error_m <= options_.position_tolerance_m &&
         (task_ == IkTask::kPosition || r.direction_error_rad <= options_.direction_tolerance_rad);
}

NumericIk::Residual NumericIk::residual(const CartesianTarget& target, const JointVector& q) const {
  FlangeJacobian j;
  const Eigen::Isometry3d pose = model_.flangePose(q, j);
  Residual r;
  const Eigen::Vector3d ep = target.position - pose.translation();
  r.position_error_m = ep.norm();
  if (task_ == IkTask::kPosition) {
    r.error = ep;
    r.jacobian = j.topRows<3>();
    return r;
  }
  // The tool axis a turns onto d about a x d. A turn about a itself changes nothing the
  // task asks for, so only the two components across a are rows (a 5-DOF arm then has a
  // square task, and a redundant one a null space the damping leaves alone).
  const Eigen::Vector3d a = pose.linear().col(2);
  const Eigen::Vector3d& d = target.tool_direction;
  const Eigen::Vector3d c = a.cross(d);
  const double angle = std::atan2(c.norm(), a.dot(d));
  const Eigen::Vector3d b1 = a.unitOrthogonal(), b2 = a.cross(b1);
  const Eigen::Vector3d turn = c.norm() > 0.0 ? Eigen::Vector3d(angle / c.norm() * c) : angle * b1;
  r.direction_error_rad = angle;
  r.error.resize(kMaxTaskRows);
  r.error << ep, reach_m_ * b1.dot(turn), reach_m_ * b2.dot(turn);
  r.jacobian.resize(kMaxTaskRows, dof());
  r.jacobian.topRows<3>() = j.topRows<3>();
  r.jacobian.row(3) = reach_m_ * b1.transpose() * j.bottomRows<3>();
  r.jacobian.row(4) = reach_m_ * b2.transpose() * j.bottomRows<3>();
  return r;
}

NumericIk::Step NumericIk::step(const Residual& r, const JointVector& q) const {
  const int n = dof();
  const double eps = options_.singular_region * reach_m_;
  const double lambda_max = options_.max_damping * reach_m_;
  JointMask blocked = JointMask::Constant(n, false);
  Step s;
  JointVector dq;
  // A joint at a limit that the step would push further is taken out and the step
  // recomputed: clamping alone would waste the step the other joints could take.
  for (int pass = 0; pass <= n; ++pass) {
    TaskMatrix jm = r.jacobian;
    for (int i = 0; i < n; ++i)
      if (blocked(i)) jm.col(i).setZero();
    const int rank = std::min(static_cast<int>(jm.rows()), n - static_cast<int>(blocked.count()));
    const Eigen::JacobiSVD<TaskMatrix> svd(jm, Eigen::ComputeThinU | Eigen::ComputeThinV);
    s.sigma = svd.singularValues().head(rank);
    s.b = svd.matrixU().leftCols(rank).transpose() * r.error;
    s.v = svd.matrixV().leftCols(rank);
    s.sigma_min_m = rank > 0 ? s.sigma(rank - 1) : 0.0;
    // The escape probes the whole arm's weakest motion, the limits clipping it there.
    if (pass == 0) s.weakest = rank > 0 ? JointVector(s.v.col(rank - 1)) : JointVector::Zero(n);
    // Damping grows smoothly from 0 at the edge of the singular region to lambda_max at
    // a singularity (Nakamura and Hanafusa 1986): Gauss-Newton steps elsewhere.
    const double ratio = s.sigma_min_m / eps;
    s.lambda2 = ratio < 1.0 ? (1.0 - ratio * ratio) * lambda_max * lambda_max : 0.0;
    dq = s.at(0.0);
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const bool pushes = (q(i) <= model_.lowerLimits()(i) && dq(i) < 0.0) ||
                          (q(i) >= model_.upperLimits()(i) && dq(i) > 0.0);
      if (!blocked(i) && pushes) changed = blocked(i) = true;
    }
    if (!changed) break;
  }
  const double e = r.error.norm();
  s.predicted_gain = e > 0.0 ? 1.0 - (r.error - r.jacobian * dq).norm() / e : 0.0;
  return s;
}

JointVector NumericIk::fitTrustRegion(const Step& s, double radius) const {
  JointVector dq = s.at(0.0);
  if (dq.norm() <= radius) return dq;
  // |dq(mu)| falls with mu; Newton on 1/|dq| - 1/radius, nearly linear in mu, climbs
  // to the root from mu = 0 without overshooting (More and Sorensen 1983).
  double mu = 0.0;
  for (int k = 0; k < 20; ++k) {
    double n2 = 0.0, slope = 0.0;
    for (Eigen::Index i = 0; i < s.sigma.size(); ++i) {
      const double d = s.sigma(i) * s.sigma(i) + s.lambda2 + mu;
      const double c = d > 0.0 ? s.sigma(i) * s.b(i) / d : 0.0;
      n2 += c * c;
      slope += c * c / d;
    }
    const double norm = std::sqrt(n2);
    if (norm <= 1.01 * radius || !(slope > 0.0)) break;
    mu += (norm / radius - 1.0) * n2 / slope;
  }
  dq = s.at(mu);
  const double norm = dq.norm();
  return norm > radius ? JointVector(dq * (radius / norm)) : dq;
}

bool NumericIk::descend(const CartesianTarget& target, const Step& s, double& radius,
                        JointVector& q, Residual& r) const {
  const double before = r.error.norm();
  for (int k = 0; k <= kMaxShrinks; ++k) {
    const JointVector dq = fitTrustRegion(s, radius);
    const JointVector trial = project(q + dq);
    const JointVector taken = trial - q;
    Residual rt = residual(target, trial);
    const double predicted = before - (r.error - r.jacobian * taken).norm();
    const double actual = before - rt.error.norm();
    const double ratio = predicted > 0.0 ? actual / predicted : -1.0;
    if (ratio < kShrinkRatio) {
      radius = 0.25 * dq.norm();
    } else if (ratio > kGrowRatio && dq.norm() >= 0.99 * radius) {
      radius = std::min(2.0 * radius, options_.max_step_rad);
    }
    if (ratio > kAcceptRatio && actual > 0.0) {
      q = trial;
      r = rt;
      return true;
    }
  }
  return false;
}

bool NumericIk::escape(const CartesianTarget& target, const Step& s, JointVector& q,
                       Residual& r) const {
  // A stationary point short of the target is a minimum (the target is out of reach) or,
  // at a singularity, a saddle (a stretched arm must bend one way or the other to reach
  // in): a probe across the weakest direction, a quarter of the trust radius each way,
  // tells them apart.
  const double before = r.error.norm();
  const double h = 0.25 * options_.max_step_rad;
  bool moved = false;
  for (const double sign : {1.0, -1.0}) {
    const JointVector trial = project(q + sign * h * s.weakest);
    Residual rt = residual(target, trial);
    if (rt.error.norm() < (1.0 - kEscapeGain) * std::min(before, r.error.norm())) {
      q = trial;
      r = rt;
      moved = true;
    }
  }
  return moved;
}

IkStatus NumericIk::solve(const CartesianTarget& target, const JointVector& seed,
                          JointVector& q) const {
  NumericIkReport report;
  return solve(target, seed, q, report);
}

IkStatus NumericIk::solve(const CartesianTarget& target_in, const JointVector& seed, JointVector& q,
                          NumericIkReport& report) const {
  report = {};
  if (seed.size() != dof() || !seed.allFinite()) {
    q = 0.5 * (model_.lowerLimits() + model_.upperLimits());
    return IkStatus::kNoConvergence;
  }
  q = project(seed);
  CartesianTarget target = target_in;
  if (!target.position.allFinite()) return IkStatus::kOutOfReach;
  if (task_ == IkTask::kPositionAndDirection) {
    const double norm = target.tool_direction.norm();
    if (!(norm > 1e-9) || !std::isfinite(norm)) return IkStatus::kSingular;
    target.tool_direction /= norm;
  }
  Residual r = residual(target, q);
  Step s;
  double radius = options_.max_step_rad;
  IkStatus status = IkStatus::kOutOfReach;
  for (int escapes = 0;;) {
    if (converged(r)) {
      status = IkStatus::kOk;
      break;
    }
    if (report.iterations == options_.max_iterations) {
      const bool singular = s.sigma_min_m < options_.singular_region * reach_m_;
      status = singular ? IkStatus::kSingular : IkStatus::kNoConvergence;
      break;
    }
    ++report.iterations;
    s = step(r, q);
    if (s.predicted_gain >= kStallFraction && descend(target, s, radius, q, r)) continue;
    if (escapes < kMaxEscapes && escape(target, s, q, r)) {
      ++escapes;
      radius = options_.max_step_rad;
      continue;
    }
    break;  // a minimum of the error short of the target: kOutOfReach
  }
  report.position_error_m = r.position_error_m;
  report.direction_error_rad = r.direction_error_rad;
  report.min_singular_value_m = s.sigma_min_m;
  return status;
}

}  // namespace hil::ctl
