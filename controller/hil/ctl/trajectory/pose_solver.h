#pragma once
// The planner's IK along the interpolator's poses: each solve seeded with the last
// solution (a numeric solver stays on its branch); a repetition of a repeat block from
// the third on seeded as the second was, so that it gives the second's angles. A
// program of dwells only holds its start angles (no IK). Within a dwell, once a solve
// returns its seed to the bit, every later one would too (the same target and seed):
// the solver keeps that fixed point instead of solving, and the check skips the rest.
#include <cstddef>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/ctl/trajectory/interpolator.h"

namespace hil::ctl {

class PoseSolver {
 public:
  PoseSolver(const InverseKinematics& ik, const JointVector& q0, bool hold_only)
      : ik_(ik), seed_(q0), repetition_seed_(q0), hold_only_(hold_only) {}
  // The joint angles for `pose`, whose segment is a dwell when `dwell`. Throws
  // std::runtime_error naming the segment and the target when it is out of reach.
  const JointVector& solve(const Pose& pose, bool dwell);
  // Whether the angles are a dwell's fixed point (its later poses need no solve).
  bool settled() const { return settled_; }

 private:
  const InverseKinematics& ik_;
  JointVector seed_, repetition_seed_, q_;
  bool hold_only_;
  bool settled_ = false;
  int settled_segment_ = -1;
};

}  // namespace hil::ctl
