#pragma once
// What hil-controller writes about a run, read back for evaluation: the per-cycle CSV
// log (references, torque commands, the tracker and probe samples as delivered) and the
// JSON summary's windows of tagged segments.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/wire/frames.h"

namespace hil::client {

struct TrackerPoint {
  int64_t time_ns = 0;                                 // sample time, emulator clock
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // base-station frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct ControllerLog {
  int joints = 0;
  std::vector<int64_t> time_ns;
  std::vector<int> segment;
  std::vector<Eigen::Vector3d> cartesian_ref;                  // interpolator output, robot frame
  std::vector<std::array<double, kMaxJoints>> torque_command;  // joint side, N m
  // Each tracker sample once, in time order (the log repeats a sample until the next).
  std::vector<TrackerPoint> t1;
  std::array<std::vector<TrackerPoint>, kMaxWorktableTrackers> worktable;
  std::vector<double> probe_gap_m;  // per cycle; NaN where the probe had no valid reading
};

// Throws std::runtime_error naming the file and the line on a malformed log.
ControllerLog readControllerLog(const std::string& path);

struct SummaryWindow {
  std::string tag, type;  // type: dwell, linear, circle
  int segment = 0;
  int64_t t_start_ns = 0, t_end_ns = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // circle
  double radius = 0.0;
};

std::vector<SummaryWindow> readSummaryWindows(const std::string& summary_json);
// The one window tagged `tag`; throws if there is none or more than one.
SummaryWindow findWindow(const std::vector<SummaryWindow>& windows, const std::string& tag,
                         const std::string& file);

}  // namespace hil::client
