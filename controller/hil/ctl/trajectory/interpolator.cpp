#include "hil/ctl/trajectory/interpolator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hil::ctl {
namespace {

// Rotates unit vector a towards unit vector b by the fraction s of the angle between.
Eigen::Vector3d slerpDirection(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double s) {
  const Eigen::Vector3d axis = a.cross(b);
  const double angle = std::atan2(axis.norm(), a.dot(b));
  if (axis.norm() < 1e-12) return a;
  return Eigen::AngleAxisd(angle * s, axis.normalized()) * a;
}

size_t periods(double duration_s, double T, long long at_least) {
  return static_cast<size_t>(std::max<long long>(at_least, std::llround(duration_s / T)));
}

}  // namespace

Interpolator::Interpolator(const PathProgram& program, const Eigen::Vector3d& start,
                           const Eigen::Vector3d& dir, double period_s, int run_out)
    : program_(program),
      T_(period_s),
      run_out_(run_out),
      state_{start, dir.normalized(), start, false},
      ranges_(program.segments.size()) {}

bool Interpolator::next(Pose& out) {
  if (!started_) {
    started_ = true;
    enter(0);
  }
  const size_t segments = program_.segments.size();
  while (segment_ < segments && k_ >= n_) leave();
  if (k_ >= n_) return false;  // the run-out is over
  if (segment_ == segments) {
    out = {state_.p, state_.v, static_cast<int>(segments) - 1,
           std::numeric_limits<double>::infinity()};
  } else {
    pose(k_, out);
  }
  out.repetition = mark_;
  mark_ = Pose::Repetition::kNone;
  ++k_;
  ++index_;
  state_.last_p = out.p;
  state_.emitted = true;
  return true;
}

bool Interpolator::inDwell() const {
  return segment_ < program_.segments.size() &&
         program_.segments[segment_].type == Segment::Type::kDwell;
}

void Interpolator::skipRestOfDwell() {
  if (!inDwell() || k_ >= n_) return;
  index_ += n_ - k_;
  k_ = n_;
  state_.last_p = state_.p;
  state_.emitted = true;
}

void Interpolator::enter(size_t i) {
  segment_ = i;
  k_ = 0;
  if (i == program_.segments.size()) {
    n_ = static_cast<size_t>(run_out_);
    return;
  }
  ranges_[i].first = index_;
  for (size_t b = 0; block_ < 0 && b < program_.repeats.size(); ++b) {
    if (program_.repeats[b].first != i) continue;
    block_ = static_cast<int>(b);
    repetition_index_ = 0;
  }
  const Segment& s = program_.segments[i];
  const Eigen::Vector3d& p = state_.p;
  switch (s.type) {
    case Segment::Type::kDwell:
      n_ = static_cast<size_t>(std::llround(s.duration_s / T_));
      break;
    case Segment::Type::kLinear: {
      dir1_ = s.tool_dir.normalized();
      // A pure reorientation still takes time: at least 1 s per radian.
      const double dur = std::max((s.to - p).norm() / s.feed,
                                  std::acos(std::clamp(state_.v.dot(dir1_), -1.0, 1.0)));
      n_ = periods(dur, T_, 1);
      velocity_ = (s.to - p) / (static_cast<double>(n_) * T_);
      break;
    }
    case Segment::Type::kCircle: {
      const Eigen::Vector3d rel = p - s.center;
      const double off = std::hypot(std::hypot(rel.x(), rel.y()) - s.radius, rel.z());
      if (off > 1e-4) {
        throw std::runtime_error("program segment " + std::to_string(i + 1) +
                                 ": a circle must start on it; the path is " +
                                 std::to_string(off * 1e3) + " mm away (add a linear move)");
      }
      a0_ = std::atan2(rel.y(), rel.x());
      total_ = 2.0 * M_PI * s.turns;
      n_ = static_cast<size_t>(std::llround(total_ * s.radius / s.feed / T_));
      rate_ = total_ / (static_cast<double>(n_) * T_);  // rad/s
      break;
    }
    case Segment::Type::kCosine:
      n_ = static_cast<size_t>(std::llround(s.cycles * s.period_s / T_));
      break;
    case Segment::Type::kQuintic:
      dir1_ = s.tool_dir.normalized();
      n_ = periods(s.duration_s, T_, 1);
      total_ = static_cast<double>(n_) * T_;
      break;
  }
}

// The end of the current segment: where the next begins, and which one it is.
void Interpolator::leave() {
  const size_t i = segment_;
  const Segment& s = program_.segments[i];
  if (s.type == Segment::Type::kLinear || s.type == Segment::Type::kQuintic) {
    state_.p = s.to;
    state_.v = dir1_;
  } else if (s.type != Segment::Type::kDwell && state_.emitted) {
    state_.p = state_.last_p;  // circle, cosine: where the last pose was
  }
  ranges_[i].second = index_;
  enter(nextSegment());
}

size_t Interpolator::nextSegment() {
  if (block_ < 0) return segment_ + 1;
  const RepeatBlock& b = program_.repeats[static_cast<size_t>(block_)];
  if (segment_ + 1 != b.first + b.count) return segment_ + 1;
  if (++repetition_index_ >= b.times) {
    block_ = -1;
    return segment_ + 1;
  }
  if (repetition_index_ == 1) {
    repetition_ = state_;
    repetition_start_ = index_;
    mark_ = Pose::Repetition::kSecond;
  } else if (skip_repetitions_) {  // the third: it and the later ones repeat the second
    index_ += static_cast<size_t>(b.times - 2) * (index_ - repetition_start_);
    block_ = -1;
    return segment_ + 1;
  } else {
    state_ = repetition_;
    mark_ = Pose::Repetition::kLater;
  }
  return b.first;
}

void Interpolator::pose(size_t k0, Pose& out) const {
  const Segment& s = program_.segments[segment_];
  const int seg = static_cast<int>(segment_);
  const Eigen::Vector3d& p = state_.p;
  const Eigen::Vector3d& v = state_.v;
  const size_t k = k0 + 1;  // the moves' poses are 1..n, a dwell's 0..n-1
  const double u = static_cast<double>(k) / static_cast<double>(n_);
  switch (s.type) {
    case Segment::Type::kDwell:
      out = {p, v, seg, static_cast<double>(k0) * T_};
      return;
    case Segment::Type::kLinear:
      out = {p + (s.to - p) * u, slerpDirection(v, dir1_, u), seg, 0.0,
             k < n_ ? velocity_ : Eigen::Vector3d::Zero().eval()};
      return;
    case Segment::Type::kCircle:
      circlePose(k, out);
      return;
    case Segment::Type::kCosine: {
      const double w = 2.0 * M_PI / s.period_s;
      const double t = static_cast<double>(k) * T_;
      out = {p + s.stroke * (0.5 - 0.5 * std::cos(w * t)), v, seg, t,
             s.stroke * (0.5 * w * std::sin(w * t))};
      return;
    }
    case Segment::Type::kQuintic: {
      const Eigen::Vector3d d = s.to - p;
      const double pos = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
      const double rate = 30.0 * u * u * (1.0 - u) * (1.0 - u) / total_;
      out = {p + d * pos, slerpDirection(v, dir1_, pos), seg, u * total_, d * rate};
      return;
    }
  }
}

void Interpolator::circlePose(size_t k, Pose& out) const {
  const Segment& s = program_.segments[segment_];
  const double a = a0_ + total_ * static_cast<double>(k) / static_cast<double>(n_);
  const Eigen::Vector3d tangent(-std::sin(a), std::cos(a), 0.0);
  out = {s.center + Eigen::Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), 0.0), state_.v,
         static_cast<int>(segment_), 0.0,
         k < n_ ? (s.radius * rate_ * tangent).eval() : Eigen::Vector3d::Zero().eval()};
}

}  // namespace hil::ctl
