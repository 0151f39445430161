#pragma once
// Where the tracking system's base station sees the robot and the worktable: the HTMs of
// the DOB-DPF paper's section 4.2 (Fig. 8), found by `hilctl experiment calibrate` and
// read by hil-controller for its tracker-fed laws. p_station = robot_in_station * p_robot.
#include <Eigen/Geometry>
#include <string>

namespace hil {

struct TrackerCalibration {
  Eigen::Isometry3d robot_in_station = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d worktable_in_station = Eigen::Isometry3d::Identity();
};

// Throws ConfigError naming the file and the key.
TrackerCalibration loadTrackerCalibration(const std::string& path);
// Throws std::runtime_error if the file cannot be written.
void saveTrackerCalibration(const std::string& path, const TrackerCalibration& c,
                            const std::string& comment);

}  // namespace hil
