#pragma once
// Contour error as in the DOB-DPF paper's Table 1: the distance from the measured
// flange position to the commanded circle, and its peak, RMS and standard deviation.
#include <Eigen/Core>
#include <vector>

namespace hil::client {

struct Circle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // of the circle's plane, unit length
};

struct ErrorStats {
  double peak = 0.0;
  double rms = 0.0;
  double std = 0.0;
  size_t samples = 0;
};

double distanceToCircle(const Circle& c, const Eigen::Vector3d& p);
ErrorStats statistics(const std::vector<double>& errors);

}  // namespace hil::client
