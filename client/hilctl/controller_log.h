#pragma once
// What hil-controller writes about a run, read back for evaluation: the per-cycle CSV
// log (references, torque commands, the tracker and probe samples as delivered) and the
// JSON summary's windows of tagged segments.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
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
  std::string file;
  int joints = 0;
  std::vector<int64_t> time_ns;
  std::vector<int> segment;
  std::vector<Eigen::Vector3d> cartesian_ref;                  // interpolator output, robot frame
  std::vector<std::array<double, kMaxJoints>> torque_command;  // joint side, N m
  std::vector<std::array<double, kMaxJoints>> q_ref, q_motor;  // rad: planned, encoders
  // Each pose sensor's samples once, in time order (the log repeats a sample until the
  // next), by the sensor's name.
  std::map<std::string, std::vector<TrackerPoint>> poses;
  // Each one-value sensor's value per cycle, NaN where it had no valid reading.
  std::map<std::string, std::vector<double>> scalars;
  // What the law published (its law_NAME_UNIT columns) per cycle, by NAME_UNIT.
  std::map<std::string, std::vector<double>> law;

  // The samples of pose sensor `name`; throws naming the file if the log has none.
  const std::vector<TrackerPoint>& pose(const std::string& name) const;
  const std::vector<double>& scalar(const std::string& name) const;
  // Signal `name` in `unit` (as a handshake spells it); throws naming the file and the
  // column if the law published no such signal.
  const std::vector<double>& lawSignal(const std::string& name, const std::string& unit) const;
  bool hasLawSignal(const std::string& name, const std::string& unit) const;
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
