#include "hil/robot/robot_description.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hil/util/config_error.h"

namespace hil {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// The principal moments of a rigid body obey the triangle inequality (each at most the
// sum of the other two); a flat plate is on the limit, and URDF decimals may round it
// just past, hence a relative tolerance of 1e-6.
void checkInertia(const std::string& file, const std::string& key, const Eigen::Matrix3d& i) {
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(i).eigenvalues();
  const double tol = 1e-6 * std::max(1e-12, m.cwiseAbs().sum());
  auto moments = [&] {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (principal moments %g, %g, %g)", m[0], m[1], m[2]);
    return std::string(buf);
  };
  if (m.minCoeff() < -tol) throw ConfigError(file, key, "not positive semi-definite" + moments());
  if (m[2] > m[0] + m[1] + tol) {
    throw ConfigError(
        file, key,
        "violates the triangle inequality" + moments() + ": no rigid body has these moments");
  }
}

LinkInertia toInertia(const std::string& file, const urdf::Link& link) {
  LinkInertia li;
  if (!link.inertial) return li;  // massless link
  const auto& in = *link.inertial;
  const std::string key = "link[" + link.name + "].inertial";
  if (!std::isfinite(in.mass) || in.mass < 0.0) throw ConfigError(file, key, "mass must be >= 0");
  for (double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz}) {
    if (!std::isfinite(v)) throw ConfigError(file, key + ".inertia", "terms must be finite");
  }
  if (in.ixx < 0 || in.iyy < 0 || in.izz < 0) {
    throw ConfigError(file, key + ".inertia", "diagonal terms must be >= 0");
  }
  li.mass = in.mass;
  li.com = Eigen::Vector3d(in.origin.position.x, in.origin.position.y, in.origin.position.z);
  double r, p, y;
  in.origin.rotation.getRPY(r, p, y);
  const bool diagonal = in.ixy == 0.0 && in.ixz == 0.0 && in.iyz == 0.0;
  if (diagonal && r == 0.0 && p == 0.0 && y == 0.0) {
    li.inertia = Eigen::Vector3d(in.ixx, in.iyy, in.izz).asDiagonal();
  } else {
    // Symmetric by construction; given in the inertial frame, rotated into the link's.
    Eigen::Matrix3d t;
    t << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d rot = toIsometry(in.origin).linear();
    li.inertia = rot * t * rot.transpose();
  }
  checkInertia(file, key + ".inertia", li.inertia);
  return li;
}

}  // namespace

RobotDescription loadRobotDescription(const std::string& urdf_path) {
  if (!std::filesystem::exists(urdf_path)) throw ConfigError(urdf_path, "", "URDF file not found");
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) throw ConfigError(urdf_path, "", "not a valid URDF (urdfdom could not parse it)");

  RobotDescription d;
  d.name = model->getName();
  d.source_file = urdf_path;
  urdf::LinkConstSharedPtr link = model->getRoot();
  if (!link) throw ConfigError(urdf_path, "", "URDF has no root link");

  for (;;) {
    if (link->child_joints.empty()) {
      throw ConfigError(urdf_path, "link[" + link->name + "]",
                        "chain ends before a fixed joint to a link named 'flange'");
    }
    if (link->child_joints.size() > 1) {
      throw ConfigError(urdf_path, "link[" + link->name + "]", "the chain must not branch");
    }
    const urdf::Joint& j = *link->child_joints.front();
    const std::string key = "joint[" + j.name + "]";
    if (j.type == urdf::Joint::FIXED) {
      if (j.child_link_name != "flange") {
        throw ConfigError(urdf_path, key, "a fixed joint is only allowed to the link 'flange'");
      }
      d.flange = toIsometry(j.parent_to_joint_origin_transform);
      break;
    }
    if (j.type != urdf::Joint::REVOLUTE) {
      throw ConfigError(urdf_path, key, "only revolute joints are supported");
    }
    JointDescription jd;
    jd.name = j.name;
    jd.child_link = j.child_link_name;
    jd.origin = toIsometry(j.parent_to_joint_origin_transform);
    jd.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
    if (jd.axis.norm() < 1e-9) throw ConfigError(urdf_path, key + ".axis", "axis must not be zero");
    jd.axis.normalize();
    if (j.limits) {
      jd.lower = j.limits->lower;
      jd.upper = j.limits->upper;
      jd.max_velocity = j.limits->velocity;
      jd.max_effort = j.limits->effort;
    }
    if (!(jd.lower < jd.upper))
      throw ConfigError(urdf_path, key + ".limit", "lower must be < upper");
    link = model->getLink(j.child_link_name);
    d.joints.push_back(jd);
    d.links.push_back(toInertia(urdf_path, *link));
  }
  if (d.joints.empty()) throw ConfigError(urdf_path, "", "no revolute joints");
  return d;
}

}  // namespace hil
