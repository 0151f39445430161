// The tracker as an external sensor: the controller's joint-angle gap from T1 (aligned to
// the sample time), and the client's HTM fits from T1-T4 (section 4.2 of the DOB-DPF paper).
#include <gtest/gtest.h>

#include <cmath>

#include "dobdpf_kinematics.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/paper_ik.h"
#include "hil/ctl/sensing/tracker_joint_sensor.h"
#include "hil/util/rng.h"
#include "hilctl/tracker_frame_fit.h"

namespace hil {
namespace {

Eigen::Isometry3d someStation() {
  Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
  s.linear() =
      Eigen::AngleAxisd(2.4, Eigen::Vector3d(0.2, -0.1, 0.95).normalized()).toRotationMatrix();
  s.translation() = Eigen::Vector3d(1.2, -0.9, 1.6);
  return s;  // robot base in the station frame
}

// What T1 reports (noise-free) when the links stand at q.
TrackerFrame t1At(const ctl::PaperIk& kin, const JointVector& q,
                  const Eigen::Isometry3d& robot_in_station, const Eigen::Vector3d& offset,
                  int64_t t) {
  const Eigen::Isometry3d f = robot_in_station * kin.forward(q);
  const Eigen::Vector3d p = f * offset;
  const Eigen::Quaterniond r(f.linear());
  TrackerFrame out;
  out.valid = true;
  out.sample_time_ns = t;
  out.position_m = {p.x(), p.y(), p.z()};
  out.orientation_wxyz = {r.w(), r.x(), r.y(), r.z()};
  return out;
}

TEST(TrackerJointSensor, GapIsTheDeflectionAtTheSampleTimeNotAtTheNewestEncoderReading) {
  const test::DobDpfKinematics arm;
  const ctl::PaperIk& ik = arm.ik;
  const ctl::PaperIk& kin = arm.ik;
  TrackerCalibration cal;
  cal.robot_in_station = someStation();
  const Eigen::Vector3d offset(0.0, 0.05, 0.0);
  ctl::TrackerJointSensor sensor(cal, offset, ik, 5);

  JointVector q_link(5);
  q_link << -0.13, 1.47, -0.82, 0.0, -2.23;
  JointVector deflection(5);
  deflection << 2e-4, -6e-4, 3e-4, 0.0, 1e-4;
  // The motors move 1 mrad per millisecond; T1 was sampled at 4 ms and arrives at 8 ms.
  const int64_t ms = 1'000'000;
  auto motor = [&](int64_t k) {
    return JointVector(q_link + deflection +
                       JointVector::Constant(5, 1e-3 * static_cast<double>(k)));
  };
  const JointVector link_at_4 = motor(4) - deflection;
  const TrackerFrame none;
  for (int64_t k = 0; k < 8; ++k) {
    EXPECT_EQ(sensor.update(k * ms, none, motor(k)), ctl::TrackerGapStatus::kNoSample);
  }
  const TrackerFrame s = t1At(kin, link_at_4, cal.robot_in_station, offset, 4 * ms);
  ASSERT_EQ(sensor.update(8 * ms, s, motor(8)), ctl::TrackerGapStatus::kNewSample);
  EXPECT_LT((sensor.gap() - deflection).norm(), 1e-9) << sensor.gap().transpose();
  EXPECT_LT((sensor.jointAngles() - link_at_4).norm(), 1e-9);
  // The same sample again is held, not re-solved.
  EXPECT_EQ(sensor.update(9 * ms, s, motor(9)), ctl::TrackerGapStatus::kHeld);
  EXPECT_LT((sensor.gap() - deflection).norm(), 1e-9);
  // No newer sample for longer than the limit: stale (the laws fall back).
  EXPECT_FALSE(sensor.stale(9 * ms, 50 * ms));
  EXPECT_FALSE(sensor.stale(54 * ms, 50 * ms));
  EXPECT_TRUE(sensor.stale(55 * ms, 50 * ms));
}

TEST(TrackerJointSensor, StaleUntilTheFirstSample) {
  const test::DobDpfKinematics arm;
  const ctl::PaperIk& ik = arm.ik;
  ctl::TrackerJointSensor sensor(TrackerCalibration{}, Eigen::Vector3d::Zero(), ik, 5);
  EXPECT_TRUE(sensor.stale(0, 50'000'000));
}

TEST(TrackerFrameFit, WorktableFromThreeTrackers) {
  const Eigen::Isometry3d w = client::worktableFrame(
      Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(1.3, 3, 0));
  EXPECT_LT((w.translation() - Eigen::Vector3d(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((w.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_THROW(client::worktableFrame(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                      Eigen::Vector3d(2, 0, 0)),
               std::runtime_error);
}

TEST(TrackerFrameFit, RobotFrameFromNoisyStraightMovesAndRests) {
  const Eigen::Isometry3d truth = someStation();
  Rng rng(5);
  auto noisy = [&](const Eigen::Vector3d& robot) {
    return Eigen::Vector3d(truth * robot +
                           1e-4 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
  };
  const Eigen::Vector3d start(0.4, 0.0, 0.2);
  std::array<Eigen::Vector3d, 3> axes;
  std::vector<client::RestPoint> rests;
  for (int a = 0; a < 3; ++a) {
    std::vector<Eigen::Vector3d> line;
    for (int k = 0; k <= 500; ++k) {  // 100 mm at 250 Hz and 50 mm/s
      line.push_back(noisy(start + Eigen::Vector3d::Unit(a) * (0.1 * k / 500.0)));
    }
    axes[static_cast<size_t>(a)] = client::lineDirection(line);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k = 0; k < 60; ++k) mean += noisy(start) / 60.0;
    rests.push_back({mean, start});
  }
  const Eigen::Isometry3d fit = client::robotFrame(axes, rests);
  // 0.1 mm noise over 100 mm moves of 500 samples: about 0.15 mrad per axis, a few um at
  // the origin.
  const Eigen::AngleAxisd err(fit.linear().transpose() * truth.linear());
  EXPECT_LT(err.angle(), 4e-4);
  EXPECT_LT((fit.translation() - truth.translation()).norm(), 5e-5);
  // A move that was not along its axis is refused.
  axes[1] = (axes[0] + axes[1]).normalized();
  EXPECT_THROW(client::robotFrame(axes, rests), std::runtime_error);
}

TEST(TrackerFrameFit, CentredAverageKeepsALineAndHasNoLag) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 20; ++k) p.emplace_back(k, 2.0 * k, 0.0);
  const auto a = client::centredAverage(p, 5);
  for (size_t k = 0; k < p.size(); ++k) EXPECT_LT((a[k] - p[k]).norm(), 1e-12) << k;
}

}  // namespace
}  // namespace hil
