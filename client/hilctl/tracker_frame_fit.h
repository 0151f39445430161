#pragma once
// The DOB-DPF paper's HTMs (section 4.2) from tracker data, base-station frame:
//  - the worktable frame from T2 (origin), T3 (on its x axis) and T4 (in its xy plane);
//  - the robot frame from T1 during straight moves along the robot's x, y and z axes
//    (their directions, fitted by least squares and made orthonormal) and from where the
//    flange rests at commanded positions between the moves (the origin).
#include <Eigen/Geometry>
#include <vector>

#include "hilctl/controller_log.h"

namespace hil::client {

Eigen::Isometry3d worktableFrame(const Eigen::Vector3d& t2, const Eigen::Vector3d& t3,
                                 const Eigen::Vector3d& t4);

// The unit direction of a straight run of points, signed from the first to the last.
Eigen::Vector3d lineDirection(const std::vector<Eigen::Vector3d>& points);

struct RestPoint {
  Eigen::Vector3d station;  // measured, base-station frame
  Eigen::Vector3d robot;    // commanded, robot frame
};

// `axes`: the measured directions of the x, y and z moves. Throws std::runtime_error if
// they are far from orthogonal (a move was not straight, or not along its axis).
Eigen::Isometry3d robotFrame(const std::array<Eigen::Vector3d, 3>& axes,
                             const std::vector<RestPoint>& rests);

// Where the flange is, from a T1 sample and T1's mounting on the flange.
Eigen::Vector3d flangeInStation(const TrackerPoint& t1, const Eigen::Vector3d& t1_in_flange);

// A centred moving average over `width` samples (odd); the ends keep what they have.
std::vector<Eigen::Vector3d> centredAverage(const std::vector<Eigen::Vector3d>& p, int width);

}  // namespace hil::client
