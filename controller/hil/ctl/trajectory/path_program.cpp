#include "hil/ctl/trajectory/path_program.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include <cmath>
#include <stdexcept>

#include "hil/ctl/trajectory/velocity_profiler.h"

namespace hil::ctl {
namespace {

// Rotates unit vector a towards unit vector b by the fraction s of the angle between.
Eigen::Vector3d slerpDirection(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double s) {
  const Eigen::Vector3d axis = a.cross(b);
  const double angle = std::atan2(axis.norm(), a.dot(b));
  if (axis.norm() < 1e-12) return a;
  return Eigen::AngleAxisd(angle * s, axis.normalized()) * a;
}

std::string where(size_t i) {
  return "program segment " + std::to_string(i + 1);
}

// The interpolator's output for one period: Cartesian position, tool direction and
// velocity.
struct Pose {
  Eigen::Vector3d p, v;
  int segment;
  double t = 0.0;  // since the segment began
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// The interpolator: poses for every period of the program, and each segment's range.
class Interpolator {
 public:
  Interpolator(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, double period_s)
      : p_(start), v_(dir.normalized()), T_(period_s) {}
  void add(const Segment& s, size_t index) {
    const size_t first = poses.size();
    const int seg = static_cast<int>(index);
    switch (s.type) {
      case Segment::Type::kDwell: {
        const auto n = static_cast<size_t>(std::llround(s.duration_s / T_));
        for (size_t k = 0; k < n; ++k) poses.push_back({p_, v_, seg, static_cast<double>(k) * T_});
        break;
      }
      case Segment::Type::kLinear:
        linear(s, seg);
        break;
      case Segment::Type::kCircle:
        circle(s, index);
        break;
      case Segment::Type::kCosine:
        cosine(s, seg);
        break;
      case Segment::Type::kQuintic:
        quintic(s, seg);
        break;
    }
    ranges.emplace_back(first, poses.size());
  }
  // Let the profiler's ramp finish at the end.
  void finish(int segment, int samples) {
    for (int k = 0; k < samples; ++k) {
      poses.push_back({p_, v_, segment, std::numeric_limits<double>::infinity()});
    }
  }
  std::vector<Pose> poses;
  std::vector<std::pair<size_t, size_t>> ranges;

 private:
  void linear(const Segment& s, int seg) {
    const double len = (s.to - p_).norm();
    const Eigen::Vector3d v1 = s.tool_dir.normalized();
    // A pure reorientation still takes time: at least 1 s per radian.
    const double dur = std::max(len / s.feed, std::acos(std::clamp(v_.dot(v1), -1.0, 1.0)));
    const auto n = static_cast<size_t>(std::max<long long>(1, std::llround(dur / T_)));
    const Eigen::Vector3d velocity = (s.to - p_) / (static_cast<double>(n) * T_);
    for (size_t k = 1; k <= n; ++k) {
      const double u = static_cast<double>(k) / static_cast<double>(n);
      poses.push_back({p_ + (s.to - p_) * u, slerpDirection(v_, v1, u), seg, 0.0,
                       k < n ? velocity : Eigen::Vector3d::Zero().eval()});
    }
    p_ = s.to;
    v_ = v1;
  }
  void circle(const Segment& s, size_t index) {
    const Eigen::Vector3d rel = p_ - s.center;
    const double off = std::hypot(std::hypot(rel.x(), rel.y()) - s.radius, rel.z());
    if (off > 1e-4) {
      throw std::runtime_error(where(index) + ": a circle must start on it; the path is " +
                               std::to_string(off * 1e3) + " mm away (add a linear move)");
    }
    const double a0 = std::atan2(rel.y(), rel.x());
    const double total = 2.0 * M_PI * s.turns;
    const auto n = static_cast<size_t>(std::llround(total * s.radius / s.feed / T_));
    const double rate = total / (static_cast<double>(n) * T_);  // rad/s
    for (size_t k = 1; k <= n; ++k) {
      const double a = a0 + total * static_cast<double>(k) / static_cast<double>(n);
      const Eigen::Vector3d tangent(-std::sin(a), std::cos(a), 0.0);
      poses.push_back(
          {s.center + Eigen::Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), 0.0), v_,
           static_cast<int>(index), 0.0,
           k < n ? (s.radius * rate * tangent).eval() : Eigen::Vector3d::Zero().eval()});
    }
    p_ = poses.empty() ? p_ : poses.back().p;
  }
  void cosine(const Segment& s, int seg) {
    const Eigen::Vector3d p0 = p_;
    const double w = 2.0 * M_PI / s.period_s;
    const auto n = static_cast<size_t>(std::llround(s.cycles * s.period_s / T_));
    for (size_t k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) * T_;
      poses.push_back({p0 + s.stroke * (0.5 - 0.5 * std::cos(w * t)), v_, seg, t,
                       s.stroke * (0.5 * w * std::sin(w * t))});
    }
    p_ = poses.empty() ? p_ : poses.back().p;
  }
  void quintic(const Segment& s, int seg) {
    const Eigen::Vector3d p0 = p_, d = s.to - p_, v1 = s.tool_dir.normalized();
    const auto n = static_cast<size_t>(std::max<long long>(1, std::llround(s.duration_s / T_)));
    const double total = static_cast<double>(n) * T_;
    for (size_t k = 1; k <= n; ++k) {
      const double u = static_cast<double>(k) / static_cast<double>(n);
      const double pos = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
      const double rate = 30.0 * u * u * (1.0 - u) * (1.0 - u) / total;
      poses.push_back({p0 + d * pos, slerpDirection(v_, v1, pos), seg, u * total, d * rate});
    }
    p_ = s.to;
    v_ = v1;
  }
  Eigen::Vector3d p_, v_;
  double T_;
};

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

// Where the plan starts in joint space: q_start itself for a program that only holds
// (no IK, any branch), else the IK's solution, which must be q_start's branch.
JointVector startAngles(const InverseKinematics& ik, const Eigen::Isometry3d& start,
                        const JointVector& q_start, bool hold_only) {
  JointVector q0;
  if (hold_only) return q_start;
  if (ik.solve({start.translation(), start.linear().col(2)}, q_start, q0) != IkStatus::kOk) {
    throw std::runtime_error("the start pose is outside the workspace of the kinematics");
  }
  if ((q0 - q_start).cwiseAbs().maxCoeff() > 0.01) {
    throw std::runtime_error(
        "the arm stands on another branch of the kinematics than the program would move it "
        "on (reset it to a pose the IK reaches, e.g. the home pose)");
  }
  return q0;
}

// IK for every pose (each solve seeded with the last), then the velocity profiler.
std::vector<ReferenceSample> profile(const PathProgram& program, const std::vector<Pose>& poses,
                                     const InverseKinematics& ik, const JointVector& q0,
                                     bool hold_only, int profiler_samples, double T) {
  std::vector<ReferenceSample> out;
  out.reserve(poses.size());
  VelocityProfiler profiler(ik.dof(), profiler_samples, T);
  profiler.reset(q0);
  JointVector prev_qd = JointVector::Zero(ik.dof());
  JointVector seed = q0;
  for (const Pose& pose : poses) {
    JointVector q = q0;
    if (!hold_only && ik.solve({pose.p, pose.v}, seed, q) != IkStatus::kOk) {
      throw std::runtime_error(where(static_cast<size_t>(pose.segment)) + ": target (" +
                               std::to_string(pose.p.x() * 1e3) + ", " +
                               std::to_string(pose.p.y() * 1e3) + ", " +
                               std::to_string(pose.p.z() * 1e3) + ") mm is out of reach");
    }
    seed = q;
    ReferenceSample r;
    r.q = profiler.step(q);
    r.qd = profiler.velocity();
    r.qdd = (r.qd - prev_qd) / T;
    prev_qd = r.qd;
    const size_t last = program.segments.size() - 1;
    addDither(program.segments[std::min(static_cast<size_t>(pose.segment), last)], pose.t, r);
    r.cartesian = pose.p;
    r.cartesian_velocity = pose.velocity;
    r.segment = pose.segment;
    out.push_back(r);
  }
  return out;
}

}  // namespace

Plan planProgram(const PathProgram& program, const InverseKinematics& ik,
                 const JointVector& q_start, int profiler_samples, double T) {
  const Eigen::Isometry3d start = ik.forward(q_start);
  const bool hold_only =
      std::all_of(program.segments.begin(), program.segments.end(),
                  [](const Segment& s) { return s.type == Segment::Type::kDwell; });
  Interpolator interpolator(start.translation(), start.linear().col(2), T);
  for (size_t i = 0; i < program.segments.size(); ++i) interpolator.add(program.segments[i], i);
  interpolator.finish(static_cast<int>(program.segments.size()) - 1, profiler_samples + 1);
  const JointVector q0 = startAngles(ik, start, q_start, hold_only);
  Plan plan;
  plan.samples = profile(program, interpolator.poses, ik, q0, hold_only, profiler_samples, T);
  for (size_t i = 0; i < program.segments.size(); ++i) {
    const Segment& s = program.segments[i];
    if (s.tag.empty()) continue;
    const auto [first, end] = interpolator.ranges[i];
    // The moving average needs m samples inside the segment before its output is on it.
    const size_t lag = static_cast<size_t>(profiler_samples);
    if (end <= first + lag)
      throw std::runtime_error(where(i) + ": tagged segment shorter than the profiler ramp");
    plan.windows.push_back({s.tag, static_cast<int>(i), first + lag, end - 1});
  }
  return plan;
}

namespace {

std::string millimetres(const Eigen::Vector3d& p_m) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) mm", p_m.x() * 1e3, p_m.y() * 1e3,
                p_m.z() * 1e3);
  return text;
}

}  // namespace

void preflightProgram(const PathProgram& program, const RobotDescription& robot) {
  if (robot.joints.empty()) return;
  // The first joint's rotation does not move its own origin; every later offset and the
  // flange's turn with the joints before them, so the flange stays within their sum.
  const Eigen::Vector3d shoulder = robot.joints.front().origin.translation();
  double reach_m = robot.flange.translation().norm();
  for (size_t j = 1; j < robot.joints.size(); ++j)
    reach_m += robot.joints[j].origin.translation().norm();
  for (size_t i = 0; i < program.segments.size(); ++i) {
    const Segment& s = program.segments[i];
    Eigen::Vector3d point;
    double distance_m = 0.0;
    if (s.type == Segment::Type::kLinear || s.type == Segment::Type::kQuintic) {
      point = s.to;
      distance_m = (s.to - shoulder).norm();
    } else if (s.type == Segment::Type::kCircle) {
      point = s.center;
      distance_m = (s.center - shoulder).norm() + s.radius;
    } else {
      continue;
    }
    if (distance_m <= reach_m + 1e-9) continue;
    char figures[160];
    std::snprintf(figures, sizeof figures,
                  " lies %.3f m from the first joint of %s, which reaches %.3f m at most",
                  distance_m, robot.name.c_str(), reach_m);
    throw std::runtime_error(where(i) + ": " +
                             (s.type == Segment::Type::kCircle
                                  ? "the circle about " + millimetres(point) + " of radius " +
                                        std::to_string(s.radius * 1e3) + " mm"
                                  : "target " + millimetres(point)) +
                             figures + " (pre-flight: the drive interface was not contacted)");
  }
}

}  // namespace hil::ctl
