#include "hil/ctl/trajectory/path_program.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include <cmath>
#include <stdexcept>

#include "hil/ctl/trajectory/interpolator.h"
#include "hil/ctl/trajectory/pose_solver.h"

namespace hil::ctl {
namespace {

std::string where(size_t i) {
  return "program segment " + std::to_string(i + 1);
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

}  // namespace

// The check: every pose's IK but those the solver knows (a settled dwell) and the
// repetitions after a block's second; the windows from the segments' ranges.
Plan planProgram(const PathProgram& program, const InverseKinematics& ik,
                 const JointVector& q_start, int profiler_samples, double T) {
  const Eigen::Isometry3d start = ik.forward(q_start);
  Plan plan;
  plan.program = program;
  plan.kinematics = &ik;
  plan.start_position = start.translation();
  plan.start_direction = start.linear().col(2);
  plan.hold_only = std::all_of(program.segments.begin(), program.segments.end(),
                               [](const Segment& s) { return s.type == Segment::Type::kDwell; });
  plan.q0 = startAngles(ik, start, q_start, plan.hold_only);
  plan.profiler_samples = profiler_samples;
  plan.period_s = T;
  Interpolator interpolator(plan.program, plan.start_position, plan.start_direction, T,
                            profiler_samples + 1);
  interpolator.skipLaterRepetitions(true);
  PoseSolver solver(ik, plan.q0, plan.hold_only);
  for (Pose pose; interpolator.next(pose); ++plan.checked_poses) {
    (void)solver.solve(pose, interpolator.inDwell() || std::isinf(pose.t));
    if (solver.settled()) interpolator.skipRestOfDwell();
  }
  plan.cycles = interpolator.index();
  for (size_t i = 0; i < program.segments.size(); ++i) {
    const Segment& s = program.segments[i];
    if (s.tag.empty()) continue;
    const auto [first, end] = interpolator.ranges()[i];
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
