#pragma once
// The NC kernel's interpolator, one control period at a time: the Cartesian pose, tool
// direction and velocity of every period of a program, segment after segment and
// repetition after repetition of its repeat: blocks, then the profiler's run-out. It
// keeps only the current segment's state, so a program of any length costs the same
// memory. Each pose is computed from its index in the segment by the closed form, as
// the planner that kept every pose computed it (the same samples to the bit).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "hil/ctl/trajectory/path_program.h"

namespace hil::ctl {

// The interpolator's output for one period.
struct Pose {
  Eigen::Vector3d p, v;  // position (m) and tool direction
  int segment = 0;
  double t = 0.0;  // since the segment began (infinite in the run-out)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // The first pose of a repeat block's second repetition (kSecond) or of a later one
  // (kLater): from the second on, every repetition starts where the second started, so
  // that they are the same samples and the check plans two of them.
  enum class Repetition { kNone, kSecond, kLater } repetition = Repetition::kNone;
};

class Interpolator {
 public:
  // From the flange's position `start` and tool direction `dir`; `run_out` poses at the
  // end hold the last one while the profiler's ramp finishes.
  Interpolator(const PathProgram& program, const Eigen::Vector3d& start, const Eigen::Vector3d& dir,
               double period_s, int run_out);
  // The next period's pose; false after the last. Throws std::runtime_error naming the
  // segment when a circle does not start on its circle.
  bool next(Pose& pose);
  // The index the next pose will have (poses skipped included).
  size_t index() const { return index_; }
  // The check's shortcuts, which leave the poses after them as they would have been:
  // the rest of the current dwell (it holds one pose), and the repetitions of a repeat
  // block after its second (they repeat the second) when about to start the third.
  bool inDwell() const;
  void skipRestOfDwell();
  void skipLaterRepetitions(bool on) { skip_repetitions_ = on; }
  // Segment i's poses are [first, end) of the indices; with repeats, the last repetition's.
  const std::vector<std::pair<size_t, size_t>>& ranges() const { return ranges_; }

 private:
  struct State {
    Eigen::Vector3d p, v, last_p;
    bool emitted;
  };
  void enter(size_t i);
  void leave();
  size_t nextSegment();
  void pose(size_t k, Pose& out) const;
  void circlePose(size_t k, Pose& out) const;

  const PathProgram& program_;
  const double T_;
  const int run_out_;
  State state_;           // where the current segment began (p_, v_ of the old planner)
  State repetition_{};    // where the current block's second repetition began
  size_t segment_ = 0;    // the current segment; segments.size(): the run-out
  size_t k_ = 0, n_ = 0;  // the next pose of the segment, its poses
  uint64_t repetition_index_ = 0;
  int block_ = -1;  // the repeat block the segment is in
  size_t index_ = 0, repetition_start_ = 0;
  bool skip_repetitions_ = false, started_ = false;
  Pose::Repetition mark_ = Pose::Repetition::kNone;
  double a0_ = 0.0, total_ = 0.0, rate_ = 0.0;  // circle: start angle, angle, rate
  Eigen::Vector3d dir1_, velocity_;             // linear, quintic: end direction; velocity
  std::vector<std::pair<size_t, size_t>> ranges_;
};

}  // namespace hil::ctl
