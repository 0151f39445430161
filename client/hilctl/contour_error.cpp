#include "hilctl/contour_error.h"

#include <algorithm>
#include <cmath>

namespace hil::client {

double distanceToCircle(const Circle& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - c.center;
  const double axial = d.dot(c.normal);
  const double radial = (d - axial * c.normal).norm();
  return std::hypot(radial - c.radius, axial);
}

ErrorStats statistics(const std::vector<double>& e) {
  ErrorStats s;
  s.samples = e.size();
  if (e.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double v : e) {
    s.peak = std::max(s.peak, std::abs(v));
    sum += v;
    sum2 += v * v;
  }
  const double n = static_cast<double>(e.size());
  const double mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  s.std = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  return s;
}

}  // namespace hil::client
