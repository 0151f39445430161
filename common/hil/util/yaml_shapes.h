#pragma once
// Shapes the configs use in several places: a pose, a rotation, a 3-vector.
#include <Eigen/Geometry>
#include <string>

#include "hil/util/yaml_reader.h"

namespace hil {

// {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}, rotations about fixed x, y, z.
Eigen::Isometry3d readPose(const YamlReader& r);
// [roll, pitch, yaw] in degrees: rotations about fixed x, y, z.
Eigen::Matrix3d readRpy(const YamlReader& r, const std::string& key);
// A list of 3 numbers, each within +-limit.
Eigen::Vector3d readVector(const YamlReader& r, const std::string& key, double limit);

}  // namespace hil
