#include "hilctl/tracker_frame_fit.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hil::client {

Eigen::Isometry3d worktableFrame(const Eigen::Vector3d& t2, const Eigen::Vector3d& t3,
                                 const Eigen::Vector3d& t4) {
  const Eigen::Vector3d x = (t3 - t2).normalized();
  const Eigen::Vector3d n = x.cross(t4 - t2);
  if ((t3 - t2).norm() < 1e-3 || n.norm() < 1e-3) {
    throw std::runtime_error("worktable trackers T2, T3, T4 are (nearly) in one line");
  }
  const Eigen::Vector3d z = n.normalized();
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.linear().col(0) = x;
  w.linear().col(1) = z.cross(x);
  w.linear().col(2) = z;
  w.translation() = t2;
  return w;
}

Eigen::Vector3d lineDirection(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) throw std::runtime_error("a straight move needs at least 3 samples");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU);
  Eigen::Vector3d d = svd.matrixU().col(0);
  if (d.dot(points.back() - points.front()) < 0.0) d = -d;
  return d;
}

Eigen::Isometry3d robotFrame(const std::array<Eigen::Vector3d, 3>& axes,
                             const std::vector<RestPoint>& rests) {
  if (rests.empty()) throw std::runtime_error("the robot frame needs at least one rest point");
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double c = std::abs(axes[static_cast<size_t>(i)].dot(axes[static_cast<size_t>(j)]));
      if (c > 0.05) {
        throw std::runtime_error(
            "the measured robot axes " + std::to_string(i) + " and " + std::to_string(j) + " are " +
            std::to_string(std::acos(std::min(1.0, c)) * 180.0 / M_PI) + " deg apart, not 90");
      }
    }
  }
  Eigen::Matrix3d m;
  m << axes[0], axes[1], axes[2];
  // The nearest rotation (orthogonal Procrustes): R = U V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0.0) throw std::runtime_error("the measured robot axes are left-handed");
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const RestPoint& p : rests) t += p.station - r * p.robot;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = t / static_cast<double>(rests.size());
  return out;
}

Eigen::Vector3d flangeInStation(const TrackerPoint& t1, const Eigen::Vector3d& t1_in_flange) {
  return t1.position - t1.orientation * t1_in_flange;
}

std::vector<Eigen::Vector3d> centredAverage(const std::vector<Eigen::Vector3d>& p, int width) {
  if (width < 1 || width % 2 == 0) throw std::invalid_argument("width must be odd and positive");
  const int half = width / 2;
  const int n = static_cast<int>(p.size());
  std::vector<Eigen::Vector3d> out(p.size());
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    const int h = std::min(i - lo, hi - i);  // symmetric: no lag at the ends either
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int k = i - h; k <= i + h; ++k) s += p[static_cast<size_t>(k)];
    out[static_cast<size_t>(i)] = s / static_cast<double>(2 * h + 1);
  }
  return out;
}

}  // namespace hil::client
