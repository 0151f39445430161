#include "hil/util/yaml_shapes.h"

#include <cmath>

namespace hil {

Eigen::Matrix3d readRpy(const YamlReader& r, const std::string& key) {
  constexpr double kDeg = M_PI / 180.0;
  const auto rpy = r.numbers(key, 3, -360.0, 360.0);
  return (Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d readPose(const YamlReader& r) {
  r.onlyKeys({"xyz_m", "rpy_deg"});
  const auto xyz = r.numbers("xyz_m", 3, -100.0, 100.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  t.linear() = readRpy(r, "rpy_deg");
  return t;
}

Eigen::Vector3d readVector(const YamlReader& r, const std::string& key, double limit) {
  const auto v = r.numbers(key, 3, -limit, limit);
  return {v[0], v[1], v[2]};
}

}  // namespace hil
