// The paper's IK (eqs. 3-9) against DH forward kinematics, and the DH table against the
// URDF the emulator is built from.
#include <gtest/gtest.h>

#include <cmath>

#include "dobdpf_kinematics.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/paper_ik.h"
#include "hil/model/rigid_body_model.h"
#include "hil/util/rng.h"

namespace hil::ctl {
namespace {

const std::string kConfig =
    std::string(HIL_SOURCE_DIR) + "/configs/controller/dobdpf_conventional.yaml";

class Kinematics : public ::testing::Test {
 protected:
  test::DobDpfKinematics arm;
  ControllerConfig& cfg = arm.cfg;
  const PaperIk& ik = arm.ik;
  const PaperIk& kin = arm.ik;  // its forward kinematics are the DH table's
};

TEST_F(Kinematics, IkThenFkReturnsTheTargetOverTheWorkspace) {
  Rng rng(3);
  int solved = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Tool points in a box around the paper's work area, tool directions within 40 deg
    // of straight down.
    const Eigen::Vector3d p(0.25 + 0.3 * rng.uniform(), -0.25 + 0.5 * rng.uniform(),
                            0.05 + 0.3 * rng.uniform());
    const double tilt = 0.7 * rng.uniform(), az = 2 * M_PI * rng.uniform();
    const Eigen::Vector3d v(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                            -std::cos(tilt));
    JointVector q;
    if (ik.solve(p, v, q) != IkStatus::kOk) continue;
    ++solved;
    const Eigen::Isometry3d t = kin.forward(q);
    ASSERT_LT((t.translation() - p).norm(), 1e-9) << "trial " << trial;
    ASSERT_LT((t.linear().col(2) - v).norm(), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(solved, 1900);  // the box lies inside the workspace
}

TEST_F(Kinematics, FkThenIkReturnsTheJointAnglesOnTheElbowUpBranch) {
  Rng rng(5);
  for (int trial = 0; trial < 500; ++trial) {
    JointVector q(5);
    q << -0.5 + rng.uniform(), 0.8 + 0.6 * rng.uniform(), -0.8 + 0.6 * rng.uniform(),
        -0.5 + rng.uniform(), -2.6 + 0.8 * rng.uniform();
    const Eigen::Isometry3d t = kin.forward(q);
    JointVector back;
    ASSERT_EQ(ik.solve(t.translation(), t.linear().col(2), back), IkStatus::kOk);
    const Eigen::Isometry3d t2 = kin.forward(back);
    EXPECT_LT((t2.translation() - t.translation()).norm(), 1e-9);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(back(i), q(i), 1e-9) << "joint " << i + 1;
  }
}

TEST_F(Kinematics, ThePapersMoveAndCircleAreReachable) {
  const Eigen::Vector3d down(0, 0, -1);
  for (int k = 0; k <= 100; ++k) {
    const double s = k / 100.0;
    JointVector q;
    EXPECT_EQ(ik.solve(Eigen::Vector3d(0.3 + 0.2 * s, 0.2 * s, 0.1 + 0.2 * s), down, q),
              IkStatus::kOk);
    const double a = 2 * M_PI * s;
    EXPECT_EQ(ik.solve(Eigen::Vector3d(0.4 + 0.1 * std::cos(a), 0.1 * std::sin(a), 0.2), down, q),
              IkStatus::kOk);
  }
}

TEST_F(Kinematics, OutOfReachIsReportedNotSolved) {
  JointVector q;
  EXPECT_EQ(ik.solve(Eigen::Vector3d(1.5, 0, 0.2), Eigen::Vector3d(0, 0, -1), q),
            IkStatus::kOutOfReach);
  EXPECT_EQ(ik.solve(Eigen::Vector3d(0.4, 0, 0.2), Eigen::Vector3d::Zero(), q),
            IkStatus::kSingular);
}

TEST_F(Kinematics, DhTableAndUrdfDescribeTheSameArm) {
  const RigidBodyModel model(cfg.robot);
  Rng rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q(5);
    for (int i = 0; i < 5; ++i) q(i) = -2.0 + 4.0 * rng.uniform();
    const Eigen::Isometry3d a = kin.forward(q), b = model.flangePose(q);
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-12);
    EXPECT_LT((a.linear() - b.linear()).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace hil::ctl
