#include "hil/ctl/trajectory/reference_stream.h"

#include <algorithm>
#include <cmath>

namespace hil::ctl {
namespace {

// A dwell's joint-space dither about the held pose, on the profiled sample.
void addDither(const Segment& s, double t, ReferenceSample& r) {
  if (s.type != Segment::Type::kDwell || s.dither_rad.empty() || t >= s.duration_s) return;
  const double w = 2.0 * M_PI * s.dither_hz;
  for (size_t j = 0; j < s.dither_rad.size() && j < static_cast<size_t>(r.q.size()); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    r.q(i) += s.dither_rad[j] * std::sin(w * t);
    r.qd(i) += s.dither_rad[j] * w * std::cos(w * t);
    r.qdd(i) -= s.dither_rad[j] * w * w * std::sin(w * t);
  }
}

}  // namespace

ReferenceStream::ReferenceStream(const Plan& plan)
    : plan_(plan),
      interpolator_(plan.program, plan.start_position, plan.start_direction, plan.period_s,
                    plan.profiler_samples + 1),
      solver_(*plan.kinematics, plan.q0, plan.hold_only),
      profiler_(plan.kinematics->dof(), plan.profiler_samples, plan.period_s),
      prev_qd_(JointVector::Zero(plan.kinematics->dof())) {
  profiler_.reset(plan.q0);
}

bool ReferenceStream::next(ReferenceSample& r) {
  if (!interpolator_.next(pose_)) return false;
  // A run-out pose holds the last one, as a dwell does.
  const bool held = interpolator_.inDwell() || std::isinf(pose_.t);
  const JointVector& q = solver_.solve(pose_, held);
  const double T = plan_.period_s;
  r.q = profiler_.step(q);
  r.qd = profiler_.velocity();
  r.qdd = (r.qd - prev_qd_) / T;
  prev_qd_ = r.qd;
  const size_t last = plan_.program.segments.size() - 1;
  addDither(plan_.program.segments[std::min(static_cast<size_t>(pose_.segment), last)], pose_.t, r);
  r.cartesian = pose_.p;
  r.cartesian_velocity = pose_.velocity;
  r.segment = pose_.segment;
  return true;
}

}  // namespace hil::ctl
