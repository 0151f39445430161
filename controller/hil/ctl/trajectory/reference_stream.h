#pragma once
// A checked plan's samples, one control period at a time, while the loop runs: the
// interpolator's pose, its IK (pose_solver.h), the velocity profiler (the only look-ahead:
// its window of m samples) and a dwell's dither. It holds a few samples' worth of state
// whatever the program's length, and next() does not allocate.
#include <cstddef>

#include "hil/ctl/trajectory/interpolator.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/ctl/trajectory/pose_solver.h"
#include "hil/ctl/trajectory/velocity_profiler.h"

namespace hil::ctl {

class ReferenceStream {
 public:
  // `plan` must outlive the stream.
  explicit ReferenceStream(const Plan& plan);
  // The next sample into `out`; false after the plan's last (plan.cycles of them).
  bool next(ReferenceSample& out);
  // The index the next sample will have.
  size_t index() const { return interpolator_.index(); }

 private:
  const Plan& plan_;
  Interpolator interpolator_;
  PoseSolver solver_;
  VelocityProfiler profiler_;
  JointVector prev_qd_;
  Pose pose_;
};

}  // namespace hil::ctl
