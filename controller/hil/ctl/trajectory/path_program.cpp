#include "hil/ctl/trajectory/path_program.h"

#include <algorithm>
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

}  // namespace

Plan planProgram(const PathProgram& program, const InverseKinematics& ik,
                 const JointVector& q_start, int profiler_samples, double T) {
  const Eigen::Isometry3d start_pose = ik.forward(q_start);
  const Eigen::Vector3d start = start_pose.translation();
  const Eigen::Vector3d start_dir = start_pose.linear().col(2);
  const bool hold_only =
      std::all_of(program.segments.begin(), program.segments.end(),
                  [](const Segment& s) { return s.type == Segment::Type::kDwell; });
  // Interpolator: Cartesian position and tool direction for every period.
  struct Pose {
    Eigen::Vector3d p, v;
    int segment;
    double t = 0.0;  // since the segment began
  };
  std::vector<Pose> poses;
  std::vector<std::pair<size_t, size_t>> ranges;
  Eigen::Vector3d p = start, v = start_dir.normalized();
  for (size_t i = 0; i < program.segments.size(); ++i) {
    const Segment& s = program.segments[i];
    const size_t first = poses.size();
    const int seg = static_cast<int>(i);
    switch (s.type) {
      case Segment::Type::kDwell: {
        const auto n = static_cast<size_t>(std::llround(s.duration_s / T));
        for (size_t k = 0; k < n; ++k) poses.push_back({p, v, seg, static_cast<double>(k) * T});
        break;
      }
      case Segment::Type::kLinear: {
        const double len = (s.to - p).norm();
        const Eigen::Vector3d v1 = s.tool_dir.normalized();
        // A pure reorientation still takes time: at least 1 s per radian.
        const double dur = std::max(len / s.feed, std::acos(std::clamp(v.dot(v1), -1.0, 1.0)));
        const auto n = static_cast<size_t>(std::max<long long>(1, std::llround(dur / T)));
        for (size_t k = 1; k <= n; ++k) {
          const double u = static_cast<double>(k) / static_cast<double>(n);
          poses.push_back({p + (s.to - p) * u, slerpDirection(v, v1, u), seg});
        }
        p = s.to;
        v = v1;
        break;
      }
      case Segment::Type::kCircle: {
        const Eigen::Vector3d rel = p - s.center;
        const double off = std::hypot(std::hypot(rel.x(), rel.y()) - s.radius, rel.z());
        if (off > 1e-4) {
          throw std::runtime_error(where(i) + ": a circle must start on it; the path is " +
                                   std::to_string(off * 1e3) + " mm away (add a linear move)");
        }
        const double a0 = std::atan2(rel.y(), rel.x());
        const double total = 2.0 * M_PI * s.turns;
        const auto n = static_cast<size_t>(std::llround(total * s.radius / s.feed / T));
        for (size_t k = 1; k <= n; ++k) {
          const double a = a0 + total * static_cast<double>(k) / static_cast<double>(n);
          poses.push_back(
              {s.center + Eigen::Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), 0.0), v,
               seg});
        }
        p = poses.empty() ? p : poses.back().p;
        break;
      }
    }
    ranges.emplace_back(first, poses.size());
  }
  // Let the profiler's ramp finish at the end.
  for (int k = 0; k < profiler_samples + 1; ++k)
    poses.push_back({p, v, static_cast<int>(program.segments.size()) - 1,
                     std::numeric_limits<double>::infinity()});

  // IK for every sample, then the velocity profiler.
  Plan plan;
  plan.samples.reserve(poses.size());
  JointVector q0;
  if (hold_only) {
    q0 = q_start;  // holding a pose needs no IK (and works on any of its branches)
  } else if (ik.solve({start, start_dir}, q_start, q0) != IkStatus::kOk) {
    throw std::runtime_error("the start pose is outside the workspace of the kinematics");
  } else if ((q0 - q_start).cwiseAbs().maxCoeff() > 0.01) {
    throw std::runtime_error(
        "the arm stands on another branch of the kinematics than the program would move it "
        "on (reset it to a pose the IK reaches, e.g. the home pose)");
  }
  VelocityProfiler profiler(ik.dof(), profiler_samples, T);
  profiler.reset(q0);
  JointVector prev_qd = JointVector::Zero(ik.dof());
  JointVector seed = q0;  // a numeric solver follows the path from sample to sample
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
    const Segment& s = program.segments[static_cast<size_t>(
        std::min<int>(pose.segment, static_cast<int>(program.segments.size()) - 1))];
    if (s.type == Segment::Type::kDwell && !s.dither_rad.empty() && pose.t < s.duration_s) {
      const double w = 2.0 * M_PI * s.dither_hz;
      for (size_t j = 0; j < s.dither_rad.size() && j < static_cast<size_t>(r.q.size()); ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        r.q(i) += s.dither_rad[j] * std::sin(w * pose.t);
        r.qd(i) += s.dither_rad[j] * w * std::cos(w * pose.t);
        r.qdd(i) -= s.dither_rad[j] * w * w * std::sin(w * pose.t);
      }
    }
    r.cartesian = pose.p;
    r.segment = pose.segment;
    plan.samples.push_back(r);
  }
  for (size_t i = 0; i < program.segments.size(); ++i) {
    const Segment& s = program.segments[i];
    if (s.tag.empty()) continue;
    const auto [first, end] = ranges[i];
    // The moving average needs m samples inside the segment before its output is on it.
    const size_t lag = static_cast<size_t>(profiler_samples);
    if (end <= first + lag)
      throw std::runtime_error(where(i) + ": tagged segment shorter than the profiler ramp");
    plan.windows.push_back({s.tag, static_cast<int>(i), first + lag, end - 1});
  }
  return plan;
}

}  // namespace hil::ctl
