#pragma once
// A serial arm as the URDF describes it, in plain Eigen types: both the emulator's
// Bullet plant and the controller's own rigid-body model are built from this.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace hil {

struct LinkInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, link-frame axes
};

struct JointDescription {
  std::string name;
  std::string child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link frame -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // in the child link frame
  double lower = 0.0, upper = 0.0, max_velocity = 0.0, max_effort = 0.0;
};

struct RobotDescription {
  std::string name;
  std::string source_file;
  std::vector<JointDescription> joints;                      // revolute joints from base to tip
  std::vector<LinkInertia> links;                            // links[i] is moved by joints[i]
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();  // last link frame -> flange
  size_t dof() const { return joints.size(); }
};

// Loads a URDF that describes one unbranched chain of revolute joints from its root
// link, ending in a fixed joint to a link named `flange`. Throws ConfigError naming the
// file and the element that is wrong.
RobotDescription loadRobotDescription(const std::string& urdf_path);

}  // namespace hil
