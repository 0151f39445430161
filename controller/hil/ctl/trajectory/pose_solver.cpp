#include "hil/ctl/trajectory/pose_solver.h"

#include <stdexcept>
#include <string>

namespace hil::ctl {

const JointVector& PoseSolver::solve(const Pose& pose, bool dwell) {
  if (hold_only_) {
    settled_ = true;
    return seed_;
  }
  if (pose.repetition == Pose::Repetition::kSecond) repetition_seed_ = seed_;
  if (pose.repetition == Pose::Repetition::kLater) seed_ = repetition_seed_;
  // A repetition starts a new entry of the segment: its fixed point is found anew.
  if (pose.repetition != Pose::Repetition::kNone || pose.segment != settled_segment_ || !dwell)
    settled_ = false;
  if (settled_) return seed_;
  if (ik_.solve({pose.p, pose.v}, seed_, q_) != IkStatus::kOk) {
    throw std::runtime_error("program segment " + std::to_string(pose.segment + 1) + ": target (" +
                             std::to_string(pose.p.x() * 1e3) + ", " +
                             std::to_string(pose.p.y() * 1e3) + ", " +
                             std::to_string(pose.p.z() * 1e3) + ") mm is out of reach");
  }
  settled_ = dwell && q_ == seed_;
  settled_segment_ = pose.segment;
  seed_ = q_;
  return seed_;
}

}  // namespace hil::ctl
