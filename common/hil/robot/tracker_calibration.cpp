#include "hil/robot/tracker_calibration.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "hil/util/yaml_reader.h"

namespace hil {
namespace {

Eigen::Isometry3d readPose(const YamlReader& r) {
  r.onlyKeys({"xyz_m", "rotation"});
  const auto t = r.numbers("xyz_m", 3, -100.0, 100.0);
  const auto m = r.numbers("rotation", 9, -1.0 - 1e-9, 1.0 + 1e-9);
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  Eigen::Matrix3d rot;
  rot << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  // A rotation, not any matrix: orthonormal and right-handed.
  if ((rot * rot.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      rot.determinant() < 0.0) {
    r.fail("rotation", "is not a rotation matrix (row-major, orthonormal, det +1)");
  }
  p.linear() = rot;
  return p;
}

void writePose(std::ostream& out, const char* key, const Eigen::Isometry3d& p) {
  const Eigen::Vector3d t = p.translation();
  const Eigen::Matrix3d r = p.linear();
  out << key << ":\n  xyz_m: [" << t.x() << ", " << t.y() << ", " << t.z() << "]\n";
  out << "  rotation: [";  // row-major
  for (int i = 0; i < 9; ++i) out << (i ? ", " : "") << r(i / 3, i % 3);
  out << "]\n";
}

}  // namespace

TrackerCalibration loadTrackerCalibration(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  root.onlyKeys({"robot_in_station", "worktable_in_station"});
  TrackerCalibration c;
  c.robot_in_station = readPose(root.child("robot_in_station"));
  if (root.has("worktable_in_station")) {
    c.worktable_in_station = readPose(root.child("worktable_in_station"));
  }
  return c;
}

void saveTrackerCalibration(const std::string& path, const TrackerCalibration& c,
                            const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write tracker calibration " + path);
  out.precision(12);
  out << "# " << comment << "\n";
  writePose(out, "robot_in_station", c.robot_in_station);
  writePose(out, "worktable_in_station", c.worktable_in_station);
  if (!out) throw std::runtime_error("cannot write tracker calibration " + path);
}

}  // namespace hil
