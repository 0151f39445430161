// Tracker: rate, latency, noise level, base-station frame, reproducible noise.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/emu/sensors/tracker.h"

namespace hil::emu {
namespace {

TrackerParams withT1(TrackerParams p) {
  p.bodies.push_back({"t1", true, Eigen::Vector3d::Zero()});
  return p;
}

TEST(Tracker, SamplesAtItsRateAndDeliversAfterItsLatency) {
  TrackerParams p;
  p.period_ns = 4'000'000;
  p.latency_ns = 6'000'000;
  p.noise_m = 0.0;
  Tracker t(withT1(p));
  for (int64_t k = 0; k <= 20; ++k) {
    const int64_t now = k * 1'000'000;
    t.update(now, Eigen::Vector3d(static_cast<double>(k), 0, 0), Eigen::Quaterniond::Identity());
    const TrackerFrame& f = t.latest(0);
    if (now < 6'000'000) {
      EXPECT_FALSE(f.valid) << now;
      continue;
    }
    ASSERT_TRUE(f.valid);
    // The newest sample older than the latency, on the 4 ms grid.
    const int64_t expect = ((now - 6'000'000) / 4'000'000) * 4'000'000;
    EXPECT_EQ(f.sample_time_ns, expect);
    EXPECT_DOUBLE_EQ(f.position_m[0], static_cast<double>(expect / 1'000'000));
  }
}

TEST(Tracker, ReportsInTheBaseStationFrameWithTheConfiguredNoise) {
  TrackerParams p;
  p.period_ns = 1'000'000;
  p.latency_ns = 0;
  p.noise_m = 1e-4;
  p.base_station.translation() = Eigen::Vector3d(1, 2, 3);
  p.base_station.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p = withT1(p);
  Tracker t(p);
  const Eigen::Vector3d world(0.4, 0.1, 0.2);
  const Eigen::Vector3d expect = p.base_station.inverse() * world;
  double sum2 = 0.0;
  const int64_t n = 20000;
  for (int64_t k = 0; k < n; ++k) {
    t.update(k * 1'000'000, world, Eigen::Quaterniond::Identity());
    const auto& f = t.latest(0);
    sum2 += std::pow(f.position_m[0] - expect.x(), 2);
  }
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(n)), 1e-4, 3e-6);
  // Same seed, same noise.
  Tracker a(p), b(p);
  for (int64_t k = 0; k < 100; ++k) {
    a.update(k * 1'000'000, world, Eigen::Quaterniond::Identity());
    b.update(k * 1'000'000, world, Eigen::Quaterniond::Identity());
    ASSERT_EQ(a.latest(0).position_m, b.latest(0).position_m);
  }
}

TEST(Tracker, FixedTrackersComeWithEachSampleInTheStationFrame) {
  TrackerParams p;
  p.period_ns = 4'000'000;
  p.latency_ns = 4'000'000;
  p.noise_m = 0.0;
  p.base_station.translation() = Eigen::Vector3d(1, -1, 2);
  p.base_station.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::array<Eigen::Vector3d, 3> table{Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0.6, 0, 0),
                                             Eigen::Vector3d(0.2, 0.4, 0)};
  p = withT1(p);
  for (int i = 0; i < 3; ++i)
    p.bodies.push_back({"t" + std::to_string(i + 2), false, table[static_cast<size_t>(i)]});
  Tracker t(p);
  for (int64_t k = 0; k <= 8; ++k) {
    t.update(k * 1'000'000, Eigen::Vector3d(0.3, 0.1, 0.2), Eigen::Quaterniond::Identity());
  }
  for (int i = 0; i < 3; ++i) {
    const TrackerFrame& f = t.latest(i + 1);
    ASSERT_TRUE(f.valid);
    EXPECT_EQ(f.sample_time_ns, t.latest(0).sample_time_ns);
    const Eigen::Vector3d back =
        p.base_station * Eigen::Vector3d(f.position_m[0], f.position_m[1], f.position_m[2]);
    EXPECT_NEAR((back - table[static_cast<size_t>(i)]).norm(), 0.0, 1e-12) << i;
  }
  // As the handshake describes them: one pose sensor each, in order.
  std::vector<SensorInfo> info;
  t.describe(info);
  ASSERT_EQ(info.size(), 4u);
  EXPECT_EQ(info[0].mounted_on, "flange");
  EXPECT_EQ(info[3].name, "t4");
  EXPECT_EQ(info[3].mounted_on, "world");
  EXPECT_EQ(info[0].channels.size(), 7u);
  EXPECT_DOUBLE_EQ(info[0].rate_hz, 250.0);
}

}  // namespace
}  // namespace hil::emu
