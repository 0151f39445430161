#pragma once
// Inverse kinematics for any URDF chain: damped least squares on the flange's geometric
// Jacobian inside a trust region, from the seed and within the joint limits.
// Allocation-free, for the cycle.
#include <optional>
#include <string_view>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/model/rigid_body_model.h"

namespace hil::ctl {

// What the solver makes the flange do.
enum class IkTask {
  kPosition,              // 3 rows: the flange origin only (arms that cannot orient the tool)
  kPositionAndDirection,  // 5 rows: the origin and the flange z axis along tool_direction
};

// The task by its config name, `position` or `position_and_direction`; nullopt otherwise.
std::optional<IkTask> ikTaskFromName(std::string_view name);

// The tolerances lie far below what any sensor resolves (a 20-bit encoder through 100:1
// is 4e-8 m at 0.7 m) and far above the forward kinematics' rounding (1e-16 m); near a
// solution Gauss-Newton squares the error per iteration, so they cost at most one more
// than 1e-6 would. Cold solves from seeds a radian or more away take up to about 25
// iterations; 50 bound a solve at about 0.25 ms (5 us per iteration on this project's
// 2-core host), a quarter of the 1 kHz period.
struct NumericIkOptions {
  //! Converged when the flange origin is this close to the target. Unit: [m].
  double position_tolerance_m = 1e-10;
  //! Converged when the flange z axis is this close to tool_direction. Unit: [rad].
  double direction_tolerance_rad = 1e-10;
  //! Iterations before giving up (kNoConvergence, or kSingular at a singularity).
  int max_iterations = 50;
  //! Trust-region radius: the largest joint step (2-norm over the joints) an iteration
  //! takes. It shrinks where the linearisation predicts poorly (near a singularity the
  //! arm would cross to another branch) and grows back to this. Unit: [rad].
  double max_step_rad = 0.2;
  //! Smallest task singular value below which damping starts, and the damping at a
  //! singularity, as fractions of the arm's reach (so one setting fits any arm). 2 % of
  //! the reach is well below the smallest singular value along the papers' paths
  //! (16 % on table 1's move and circle, 29 % on the 2-link arm's cosine path), so the
  //! damping stays out of their way; at a singularity it bounds the step to
  //! 1 / (2 lambda) = 25 / reach rad per metre of error.
  double singular_region = 0.02;
  double max_damping = 0.02;
};

// How a solve went: for tests and the log, not needed to use the result.
struct NumericIkReport {
  int iterations = 0;
  double position_error_m = 0.0;
  double direction_error_rad = 0.0;
  double min_singular_value_m = 0.0;  // of the task Jacobian where the last iteration began
};

class NumericIk final : public InverseKinematics {
 public:
  NumericIk(const RigidBodyModel& model, IkTask task, const NumericIkOptions& options = {});

  int dof() const override { return model_.dof(); }
  Eigen::Isometry3d forward(const JointVector& q) const override { return model_.flangePose(q); }
  // kOk: converged. kOutOfReach: the error stopped falling short of the target (beyond
  // the workspace, or beyond the joint limits on the seed's branch); also a non-finite
  // target. kSingular: no tool direction to follow, or the iteration limit reached at a
  // singularity. kNoConvergence: the limit reached elsewhere, or an unusable seed.
  // q is always finite and within the limits.
  IkStatus solve(const CartesianTarget& target, const JointVector& seed,
                 JointVector& q) const override;
  IkStatus solve(const CartesianTarget& target, const JointVector& seed, JointVector& q,
                 NumericIkReport& report) const;

  IkTask task() const { return task_; }
  //! The length that puts direction errors on the scale of position errors. Unit: [m].
  double reach() const { return reach_m_; }

 private:
  struct Residual;
  struct Step;
  JointVector project(const JointVector& q) const;
  bool converged(const Residual& r) const;
  Residual residual(const CartesianTarget& target, const JointVector& q) const;
  Step step(const Residual& r, const JointVector& q) const;
  JointVector fitTrustRegion(const Step& s, double radius) const;
  bool descend(const CartesianTarget& target, const Step& s, double& radius, JointVector& q,
               Residual& r) const;
  bool escape(const CartesianTarget& target, const Step& s, JointVector& q, Residual& r) const;

  RigidBodyModel model_;
  IkTask task_;
  NumericIkOptions options_;
  double reach_m_;
};

}  // namespace hil::ctl
