#pragma once
// The NC kernel's program: dwells, linear moves, circles and cosine strokes in the robot
// base frame, with the tool direction interpolated along linear moves, and repeat: blocks.
// Checked end to end at start-up (every pose's IK known to succeed before the drives are
// enabled) without keeping its samples; a ReferenceStream (reference_stream.h) turns it
// into joint targets one control period at a time while the loop runs (interpolator +
// IK + velocity profiler), so that memory does not grow with the program's length.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/model/joint_vector.h"
#include "hil/robot/robot_description.h"

namespace hil::ctl {

struct Segment {
  enum class Type { kDwell, kLinear, kCircle, kCosine, kQuintic } type = Type::kDwell;
  double duration_s = 0.0;  // dwell, quintic
  // dwell: a joint-space sinusoid about the held pose (rad per joint, Hz), so that the
  // motors keep moving and the reducers' static friction averages out of the torques.
  std::vector<double> dither_rad;
  double dither_hz = 0.0;
  // linear, m; quintic: a straight line to `to` in duration_s, timed by the DFF paper's
  // eq. 21, p = p0 + s (to - p0), s = 10 u^3 - 15 u^4 + 6 u^5, u = t / duration_s (at rest
  // at both ends, no jerk step at the start)
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool_dir = Eigen::Vector3d(0, 0, -1);
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // circle (in a plane z = const), m
  double radius = 0.0;
  double feed = 0.05;  // m/s
  double turns = 1.0;
  // cosine: p(t) = p0 + stroke (1 - cos(2 pi t / period)) / 2 for `cycles` periods, from
  // rest to rest (the ABDOB paper's eq. 14 with stroke -0.2 m and a 12 s period).
  Eigen::Vector3d stroke = Eigen::Vector3d::Zero();
  double period_s = 1.0;
  double cycles = 1.0;
  std::string tag;
};

// Segments first .. first + count - 1, `times` times over (program YAML `repeat:`).
struct RepeatBlock {
  size_t first = 0, count = 0;
  uint64_t times = 1;
};

struct PathProgram {
  std::vector<Segment> segments;
  std::vector<RepeatBlock> repeats;  // in order, disjoint, no tagged segment inside
};

// One sample of the planned reference.
struct ReferenceSample {
  JointVector q, qd, qdd;     // profiled joint targets
  Eigen::Vector3d cartesian;  // interpolator output before profiling
  Eigen::Vector3d cartesian_velocity = Eigen::Vector3d::Zero();  // its derivative, analytic
  int segment = 0;
};

struct PlannedWindow {
  std::string tag;
  int segment = 0;
  size_t first_sample = 0;  // the profiled reference lies on the segment's path
  size_t last_sample = 0;   // from first to last, inclusive
};

// A checked program: what a ReferenceStream needs to produce its samples, not the samples.
struct Plan {
  PathProgram program;                              // a copy: the streams read it
  const InverseKinematics* kinematics = nullptr;    // must outlive the plan's streams
  Eigen::Vector3d start_position, start_direction;  // the flange at q_start
  JointVector q0;                                   // where the reference starts
  bool hold_only = false;                           // dwells only: q0 held, no IK
  int profiler_samples = 1;
  double period_s = 1e-3;
  size_t cycles = 0;                   // samples of the whole program
  size_t checked_poses = 0;            // poses the check solved; it skipped the others
  std::vector<PlannedWindow> windows;  // one per tagged segment
};

// Plans from the current joint angles `q_start` (flange pose: their forward kinematics).
// A program of dwells only holds q_start, whatever the pose; any other must start on the
// kinematics' branch through q_start. Throws std::runtime_error naming the segment when
// a target is out of reach or a circle does not start on its circle. The check solves
// the IK of every pose but those a dwell repeats once its angles are a fixed point and
// the repetitions of a block after its second (they are the second's, see Interpolator):
// its work grows with the program's segments, not its duration.
Plan planProgram(const PathProgram& program, const InverseKinematics& kinematics,
                 const JointVector& q_start, int profiler_samples, double period_s);

// The pre-flight, before the drive interface is contacted (it needs no joint angles):
// every absolute target (a linear or quintic move's end, a circle's farthest point) must
// lie within the arm's reach, the distance from its first joint that the links span when
// stretched out. Throws std::runtime_error naming the segment, the point (mm), its
// distance and the reach (m). Passing it is necessary, not sufficient: planProgram
// checks every sample after the handshake.
void preflightProgram(const PathProgram& program, const RobotDescription& robot);

}  // namespace hil::ctl
