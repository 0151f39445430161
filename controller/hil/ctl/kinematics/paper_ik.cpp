#include "hil/ctl/kinematics/paper_ik.h"

#include <cmath>
#include <stdexcept>

namespace hil::ctl {

DhKinematics::DhKinematics(std::vector<DhRow> rows, const Eigen::Isometry3d& tool)
    : rows_(std::move(rows)), tool_(tool) {
  if (rows_.empty() || rows_.size() > static_cast<size_t>(kMaxJoints)) {
    throw std::invalid_argument("DH table must have 1.." + std::to_string(kMaxJoints) + " rows");
  }
}

Eigen::Isometry3d DhKinematics::forward(const JointVector& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < rows_.size(); ++i) {
    const DhRow& r = rows_[i];
    t = t *
        Eigen::AngleAxisd(q(static_cast<Eigen::Index>(i)) + r.theta_offset,
                          Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(r.a, 0.0, r.d) * Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX());
  }
  return t * tool_;
}

PaperIk::PaperIk(const DhKinematics& k) : kin_(k) {
  const auto& r = k.rows();
  if (r.size() != 5) throw std::invalid_argument("the paper's IK is for a 5-DOF arm");
  d1_ = r[0].d;
  d2_ = -r[1].d;
  a2_ = r[1].a;
  a3_ = r[2].a;
  d4_ = r[3].d;
  d6_ = r[4].a;
}

IkStatus PaperIk::solve(const CartesianTarget& target, const JointVector&, JointVector& q) const {
  return solve(target.position, target.tool_direction, q);
}

IkStatus PaperIk::solve(const Eigen::Vector3d& p, const Eigen::Vector3d& tool_dir,
                        JointVector& q) const {
  const double n = tool_dir.norm();
  if (!(n > 1e-9)) return IkStatus::kSingular;
  const Eigen::Vector3d v = tool_dir / n;  // V_TO
  const Eigen::Vector3d w = p - d6_ * v;   // wrist centre (joint 5), eq. 4's right-hand side

  // eq. 3, on the wrist centre.
  const double rho = std::hypot(w.x(), w.y());
  if (rho <= std::abs(d2_) + 1e-9) return IkStatus::kSingular;
  const double th1 = std::atan2(w.y(), w.x()) - std::asin(d2_ / rho);

  // eq. 4: the wrist centre in the J1 frame.
  const double c1 = std::cos(th1), s1 = std::sin(th1);
  const double x5 = c1 * w.x() + s1 * w.y();
  const double z5 = w.z();

  // eqs. 5-6 in the arm plane.
  const double l3 = std::hypot(a3_, d4_);
  const double dz = z5 - d1_;
  const double d = std::hypot(x5, dz);
  const double cos_a = (a2_ * a2_ + d * d - l3 * l3) / (2.0 * d * a2_);
  const double cos_b = (d * d - a2_ * a2_ - l3 * l3) / (2.0 * a2_ * l3);
  if (std::abs(cos_a) > 1.0 || std::abs(cos_b) > 1.0) return IkStatus::kOutOfReach;
  const double th2 = std::acos(cos_a) + std::atan2(dz, x5);
  const double th3 = std::acos(cos_b) + std::atan2(a3_, d4_);

  // eq. 8: forearm direction (the J4 axis).
  const double e = th2 - th3;
  const Eigen::Vector3d x3(std::cos(e) * c1, std::cos(e) * s1, std::sin(e));
  // eq. 7: angle between Y1 and Z5 = X3 x V / |X3 x V|.
  const Eigen::Vector3d y1(-s1, c1, 0.0);
  const Eigen::Vector3d cross = x3.cross(v);
  double th4 = 0.0;
  if (cross.norm() > 1e-9) {
    const Eigen::Vector3d z5v = cross.normalized();
    th4 = std::acos(std::clamp(y1.dot(z5v), -1.0, 1.0));
    if (y1.cross(z5v).dot(x3) < 0.0) th4 = -th4;
  }
  // eq. 9.
  const double th5 = std::acos(std::clamp(v.dot(x3), -1.0, 1.0));

  // The paper's angles in this arm's DH joint coordinates: theta2 is the upper arm's
  // elevation, theta3 the bend below it (forearm elevation theta2 - theta3), and the
  // DH frame of joint 3 points its x axis across the forearm (hence pi/2 - theta3).
  // The DH joint-5 axis z4 is the paper's -Z5, so theta5 turns the other way, from the
  // joint-4 frame's x axis, a quarter turn from the forearm.
  q.resize(5);
  q(0) = th1;
  q(1) = th2;
  q(2) = M_PI / 2.0 - th3;
  q(3) = th4;
  q(4) = -th5 - M_PI / 2.0;
  for (int i = 3; i < 5; ++i) q(i) = std::remainder(q(i), 2.0 * M_PI);  // into [-pi, pi]
  return IkStatus::kOk;
}

}  // namespace hil::ctl
