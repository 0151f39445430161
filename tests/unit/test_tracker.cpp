// Tracker: rate, latency, noise level, base-station frame, reproducible noise; the errors
// beyond white noise (timestamp jitter, distance-dependent noise, the field's warp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

TEST(Tracker, WithoutTheNewKeysEachSampleIsTheTruthPlusTheSeededWhiteNoise) {
  TrackerParams p;
  p.period_ns = 1'000'000;
  p.latency_ns = 0;
  p.noise_m = 1e-4;
  p.base_station.translation() = Eigen::Vector3d(1.2, -0.9, 1.6);
  p.seed = 11;
  p = withT1(p);
  p.bodies.push_back({"t2", false, Eigen::Vector3d(0.25, -0.25, 0.02)});
  Tracker t(p);
  Rng rng(p.seed);  // the noise, three draws per tracker in order, nothing else
  for (int64_t k = 0; k < 200; ++k) {
    const Eigen::Vector3d flange(0.3 + 0.001 * static_cast<double>(k), 0.0, 0.1);
    t.update(k * 1'000'000, flange, Eigen::Quaterniond::Identity());
    for (int b = 0; b < 2; ++b) {
      const Eigen::Vector3d world = b == 0 ? flange : p.bodies[1].at;
      const Eigen::Vector3d truth = p.base_station.inverse() * world;
      for (size_t i = 0; i < 3; ++i) {
        ASSERT_EQ(t.latest(b).position_m[i], truth[static_cast<int>(i)] + 1e-4 * rng.normal());
      }
    }
  }
}

TEST(Tracker, NoiseAtTwiceTheReferenceDistanceIsFourTimesThatAtIt) {
  TrackerParams p;
  p.period_ns = 1'000'000;
  p.latency_ns = 0;
  p.noise_m = 1e-4;
  p.noise_reference_distance_m = 1.5;
  // The station looks along its own x axis: one tracker at 1.5 m, one at 3 m.
  p.bodies.push_back({"near", false, Eigen::Vector3d(1.5, 0, 0)});
  p.bodies.push_back({"far", false, Eigen::Vector3d(0, 3.0, 0)});
  Tracker t(p);
  const int n = 40000;
  std::array<double, 2> sum2{0.0, 0.0};
  for (int64_t k = 0; k < n; ++k) {
    t.update(k * 1'000'000, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    for (int b = 0; b < 2; ++b) {
      const Eigen::Vector3d at = p.bodies[static_cast<size_t>(b)].at;
      for (int i = 0; i < 3; ++i) sum2[b] += std::pow(t.latest(b).position_m[i] - at[i], 2);
    }
  }
  // Each from 3n deviates: relative standard error 1/sqrt(6n) = 0.2 %; 1 % is 5 of them.
  const double near = std::sqrt(sum2[0] / (3.0 * n)), far = std::sqrt(sum2[1] / (3.0 * n));
  EXPECT_NEAR(near, 1e-4, 1e-6);
  EXPECT_NEAR(far / near, 4.0, 0.04 * std::sqrt(2.0));
}

// A flange moving along x at 1 m/s, sampled every 1 ms, its samples taken every 4 ms.
std::vector<double> stampErrorsOnAMovingFlange(double jitter_s, int sets) {
  TrackerParams p;
  p.period_ns = 4'000'000;
  p.latency_ns = 0;
  p.noise_m = 0.0;
  p.jitter_s = jitter_s;
  p = withT1(p);
  p.bodies.push_back({"table", false, Eigen::Vector3d(0.2, 0.3, 0.0)});
  Tracker t(p);
  std::vector<double> error_s;
  for (int64_t k = 0; static_cast<int>(error_s.size()) < sets; ++k) {
    const double now_s = static_cast<double>(k) * 1e-3;
    t.update(k * 1'000'000, Eigen::Vector3d(now_s, 0, 0), Eigen::Quaterniond::Identity());
    const TrackerFrame& f = t.latest(0);
    if (k % 4 != 0 || k == 0) continue;
    // A fixed tracker is where it is, whenever it was seen.
    EXPECT_EQ(t.latest(1).position_m[0], 0.2);
    const double stamp_s = static_cast<double>(f.sample_time_ns) * 1e-9;
    error_s.push_back((f.position_m[0] - stamp_s) / 1.0);  // position error / velocity
  }
  return error_s;
}

TEST(Tracker, TimestampJitterShowsAsVelocityTimesJitterWithTheConfiguredSpread) {
  const int n = 20000;
  const std::vector<double> error_s = stampErrorsOnAMovingFlange(2e-4, n);
  double mean = 0.0, sum2 = 0.0;
  for (double e : error_s) mean += e / n;
  for (double e : error_s) sum2 += (e - mean) * (e - mean);
  // Standard error of the spread 1/sqrt(2n) = 0.5 %: 3 % is six of them.
  EXPECT_NEAR(std::sqrt(sum2 / (n - 1)), 2e-4, 6e-6);
  EXPECT_NEAR(mean, 0.0, 5.0 * 2e-4 / std::sqrt(n));
  // Without it the sample is where the flange was at its stamp.
  for (double e : stampErrorsOnAMovingFlange(0.0, 100)) EXPECT_NEAR(e, 0.0, 1e-12);
}

FieldDistortionParams distortion(uint64_t seed) {
  FieldDistortionParams d;
  d.peak_m = 2e-4;
  d.radius_m = 0.5;
  d.seed = seed;
  return d;
}

// Uniform in the ball of `radius` round `centre`.
Eigen::Vector3d inBall(Rng& rng, const Eigen::Vector3d& centre, double radius) {
  for (;;) {
    const Eigen::Vector3d u(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (u.norm() <= 1.0) return centre + radius * u;
  }
}

TEST(FieldDistortion, ReachesItsPeakOverTheWorkingBallAndNoMore) {
  const Eigen::Vector3d centre(0.3, -0.2, 1.9);
  const FieldDistortion w(distortion(7), centre);
  EXPECT_EQ(w(centre), Eigen::Vector3d::Zero());
  Rng rng(3);
  double largest = 0.0;
  for (int k = 0; k < 100000; ++k) {
    Eigen::Vector3d p = inBall(rng, centre, 0.5);
    if (k % 2 == 0) p = centre + 0.5 * (p - centre).normalized();  // the surface too
    largest = std::max(largest, w(p).norm());
  }
  EXPECT_LE(largest, 2e-4 * 1.01);
  EXPECT_GE(largest, 2e-4 * 0.97);
  EXPECT_FALSE(FieldDistortion().active());
  EXPECT_EQ(FieldDistortion()(centre), Eigen::Vector3d::Zero());
}

TEST(FieldDistortion, IsSmoothDeterministicForASeedAndDifferentForAnother) {
  const Eigen::Vector3d centre(0.0, 0.0, 2.0);
  const FieldDistortion a(distortion(7), centre), b(distortion(7), centre),
      c(distortion(8), centre);
  Rng rng(5);
  double differ = 0.0;
  for (int k = 0; k < 2000; ++k) {
    // Inside half the radius every chord is at least 0.87 of the diameter, so (Markov's
    // inequality, |f'| <= 8 max|f| / length for a quadratic on a segment) the slope is
    // below 8 peak / (0.87 diameter) = 9.2 peak/m.
    const Eigen::Vector3d p = inBall(rng, centre, 0.25);
    const Eigen::Vector3d step = 1e-3 * inBall(rng, Eigen::Vector3d::Zero(), 1.0).normalized();
    EXPECT_LE((a(p + step) - a(p)).norm(), 10.0 * 2e-4 * 1e-3) << k;
    ASSERT_EQ(a(p), b(p));
    differ = std::max(differ, (a(p) - c(p)).norm());
  }
  EXPECT_GE(differ, 0.2 * 2e-4);
}

TEST(Tracker, AllTrackersSeeTheSameWarpOfTheField) {
  TrackerParams p;
  p.period_ns = 1'000'000;
  p.latency_ns = 0;
  p.noise_m = 0.0;
  p.base_station.translation() = Eigen::Vector3d(1.2, -0.9, 1.6);
  p.distortion = distortion(7);
  p.distortion.centre_m = Eigen::Vector3d(0.4, 0.0, 0.1);
  const Eigen::Vector3d spot(0.6, 0.2, 0.05);
  p = withT1(p);
  p.bodies.push_back({"table", false, spot});
  Tracker t(p);
  t.update(0, spot, Eigen::Quaterniond::Identity());
  const Eigen::Vector3d truth = p.base_station.inverse() * spot;
  const FieldDistortion field(p.distortion, p.base_station.inverse() * p.distortion.centre_m);
  for (int b = 0; b < 2; ++b) {
    const auto& m = t.latest(b).position_m;
    const Eigen::Vector3d seen(m[0], m[1], m[2]);
    EXPECT_EQ(seen, truth + field(truth)) << b;
    EXPECT_GT((seen - truth).norm(), 1e-6) << b;
  }
}

}  // namespace
}  // namespace hil::emu
