#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hilctl/contour_error.h"

namespace hil::client {
namespace {

TEST(ContourError, DistanceToTheCircleInItsPlaneAndAcross) {
  const Circle c{Eigen::Vector3d(0.4, 0.0, 0.2), 0.1};
  EXPECT_NEAR(distanceToCircle(c, {0.5, 0.0, 0.2}), 0.0, 1e-15);
  EXPECT_NEAR(distanceToCircle(c, {0.4, 0.103, 0.2}), 0.003, 1e-12);  // radial
  EXPECT_NEAR(distanceToCircle(c, {0.3, 0.0, 0.198}), 0.002, 1e-12);  // sag below the plane
  EXPECT_NEAR(distanceToCircle(c, {0.4 + 0.103 / std::sqrt(2.0), 0.103 / std::sqrt(2.0), 0.204}),
              0.005, 1e-12);
}

TEST(ContourError, PeakRmsAndStd) {
  const ErrorStats s = statistics({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.peak, 4.0);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_EQ(s.samples, 4u);
}

TEST(ContourError, ACircleInAnyPlaneGivesTheSameDistancesAsInItsOwnFrame) {
  const Circle flat{{0.4, 0.0, 0.2}, 0.1};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(1.0, -0.5, 0.3);
  const Circle moved{t * flat.center, flat.radius, t.linear() * flat.normal};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.0, 0.2), Eigen::Vector3d(0.4, 0.103, 0.2),
                                   Eigen::Vector3d(0.3, 0.01, 0.198)}) {
    EXPECT_NEAR(distanceToCircle(moved, t * p), distanceToCircle(flat, p), 1e-12);
  }
}

}  // namespace
}  // namespace hil::client
