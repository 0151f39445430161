// The damped-least-squares IK on the URDF chain: against the DOB-DPF paper's closed form
// along the table-1 program, and against the analytic 2-link IK on the planar arm of the
// acceleration-based DOB paper, with its joint limits, out-of-reach targets and a seed at
// a singularity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "dobdpf_kinematics.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/paper_ik.h"
#include "hil/ctl/trajectory/path_program.h"

#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/robot/robot_description.h"
#include "hil/util/rng.h"
#include "plan_samples.h"

namespace hil::ctl {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// For RecordProperty: std::to_string prints 0.000000 for these figures.
std::string sci(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

bool finiteAndWithin(const RigidBodyModel& m, const JointVector& q) {
  return q.size() == m.dof() && q.allFinite() && (q.array() >= m.lowerLimits().array()).all() &&
         (q.array() <= m.upperLimits().array()).all();
}

class DobDpfArm : public ::testing::Test {
 protected:
  test::DobDpfKinematics dobdpf;
  ControllerConfig& cfg = dobdpf.cfg;
  const PaperIk& paper = dobdpf.ik;
  const PaperIk& kin = dobdpf.ik;
  RigidBodyModel model{cfg.robot};
  NumericIk ik{model, IkTask::kPositionAndDirection};
  JointVector home = homePose();

  JointVector homePose() const {
    const auto cfg_emu = emu::loadEmulatorConfig(kSrc + "/configs/emulator/dobdpf.yaml");
    JointVector q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q(i) = cfg_emu.plant.home[static_cast<size_t>(i)];
    return q;
  }

  // The table-1 program's Cartesian targets, one per 1 ms period, from the home pose:
  // the interpolator of the NC kernel, before the joint-space profiler.
  std::vector<CartesianTarget> table1Targets() const {
    const PathProgram program = loadProgram(kSrc + "/configs/experiments/table1.yaml");
    const Plan plan = planProgram(program, paper, home, cfg.profiler_samples, 1e-3);
    const std::vector<ReferenceSample> samples = test::samplesOf(plan);
    std::vector<CartesianTarget> targets;
    for (const ReferenceSample& s : samples)
      targets.push_back({s.cartesian, program.segments[static_cast<size_t>(s.segment)].tool_dir});
    return targets;
  }
};

TEST_F(DobDpfArm, TheHomePosePointsTheToolDownAsTheTable1ProgramDoes) {
  // Else the move's slerped tool direction would differ from the targets used here.
  EXPECT_LT(angleBetween(kin.forward(home).linear().col(2), Eigen::Vector3d(0, 0, -1)), 1e-5);
}

TEST_F(DobDpfArm, DhTableAndUrdfPlaceTheFlangeAlikeAtThePapersSolutionsAlongTable1) {
  // PaperIk inverts the DH table, NumericIk the URDF chain: comparing their joint angles
  // means something only if the two forward kinematics agree where the program goes.
  const std::vector<CartesianTarget> targets = table1Targets();
  double worst = 0.0;
  for (const CartesianTarget& t : targets) {
    JointVector q;
    ASSERT_EQ(paper.solve(t.position, t.tool_direction, q), IkStatus::kOk);
    worst = std::max(worst, (kin.forward(q).matrix() - ik.forward(q).matrix()).norm());
  }
  RecordProperty("samples", static_cast<int>(targets.size()));
  RecordProperty("worst_pose_difference", sci(worst));
  EXPECT_LT(worst, 1e-12);
}

// The closed form takes theta4 from an acos near 1 (the tool points down, theta4 = 0),
// which resolves angles to sqrt(2 eps) = 2.1e-8 rad: the agreement can be no better.
// Where the two differ by more than the solver's own tolerance allows, the closed form's
// answer is shown to be the one that misses the target.
constexpr double kPaperAcosResolutionRad = 2.1e-8;

TEST_F(DobDpfArm, AgreesWithThePapersClosedFormAlongTheTable1MoveAndCircle) {
  const std::vector<CartesianTarget> targets = table1Targets();
  ASSERT_GT(targets.size(), 10000u);  // the 628 mm circle at 50 mm/s alone is 12.6 s
  JointVector seed = home;
  double worst_q = 0.0, worst_others = 0.0, worst_p = 0.0, worst_dir = 0.0;
  int worst_iterations = 0, paper_misses = 0;
  for (size_t k = 0; k < targets.size(); ++k) {
    const CartesianTarget& t = targets[k];
    JointVector q_paper, q;
    ASSERT_EQ(paper.solve(t.position, t.tool_direction, q_paper), IkStatus::kOk);
    NumericIkReport report;
    ASSERT_EQ(ik.solve(t, seed, q, report), IkStatus::kOk) << "sample " << k;
    const Eigen::Isometry3d f = ik.forward(q);
    const double dp = (f.translation() - t.position).norm();
    const double dv = angleBetween(f.linear().col(2), t.tool_direction);
    const double dq = (q - q_paper).cwiseAbs().maxCoeff();
    JointVector others = q - q_paper;
    others(3) = 0.0;  // theta4: the closed form's acos
    worst_others = std::max(worst_others, others.cwiseAbs().maxCoeff());
    if (dq > 1e-9) {
      const Eigen::Isometry3d fp = kin.forward(q_paper);
      const double paper_miss = (fp.translation() - t.position).norm() +
                                ik.reach() * angleBetween(fp.linear().col(2), t.tool_direction);
      EXPECT_GT(paper_miss, dp + ik.reach() * dv) << "sample " << k;
      ++paper_misses;
    }
    worst_q = std::max(worst_q, dq);
    worst_p = std::max(worst_p, dp);
    worst_dir = std::max(worst_dir, dv);
    worst_iterations = std::max(worst_iterations, report.iterations);
    seed = q;  // as in the cycle: the last solution seeds the next
  }
  RecordProperty("samples", static_cast<int>(targets.size()));
  RecordProperty("worst_joint_difference_rad", sci(worst_q));
  RecordProperty("samples_where_the_closed_form_misses", paper_misses);
  RecordProperty("worst_position_error_m", sci(worst_p));
  RecordProperty("worst_direction_error_rad", sci(worst_dir));
  RecordProperty("worst_iterations", worst_iterations);
  RecordProperty("worst_difference_of_joints_but_4_rad", sci(worst_others));
  EXPECT_LT(worst_q, 2 * kPaperAcosResolutionRad);
  EXPECT_LT(worst_others, 1e-9);
  EXPECT_LT(worst_p, 1e-10);
  EXPECT_LT(worst_dir, 1e-10);
  // One period's 50 um step from the last solution: Gauss-Newton needs one or two.
  EXPECT_LE(worst_iterations, 3);
}

TEST_F(DobDpfArm, ReachesEveryPointOfTheCircleFromTheHomePose) {
  double worst_q = 0.0;
  int worst_iterations = 0;
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * M_PI * k / 72.0;
    const CartesianTarget t{Eigen::Vector3d(0.4 + 0.1 * std::cos(a), 0.1 * std::sin(a), 0.2)};
    JointVector q_paper, q;
    ASSERT_EQ(paper.solve(t.position, t.tool_direction, q_paper), IkStatus::kOk);
    NumericIkReport report;
    ASSERT_EQ(ik.solve(t, home, q, report), IkStatus::kOk) << "point " << k;
    worst_q = std::max(worst_q, (q - q_paper).cwiseAbs().maxCoeff());
    worst_iterations = std::max(worst_iterations, report.iterations);
  }
  RecordProperty("worst_joint_difference_rad", sci(worst_q));
  RecordProperty("worst_iterations", worst_iterations);
  EXPECT_LT(worst_q, 2 * kPaperAcosResolutionRad);
  EXPECT_LE(worst_iterations, 12);
}

TEST_F(DobDpfArm, UnreachableOrDegenerateTargetsAreReportedWithFiniteAnglesInTheLimits) {
  JointVector q;
  EXPECT_EQ(ik.solve({Eigen::Vector3d(1.5, 0, 0.2)}, home, q), IkStatus::kOutOfReach);
  EXPECT_TRUE(finiteAndWithin(model, q));
  EXPECT_EQ(ik.solve({Eigen::Vector3d(0.4, 0, 0.2), Eigen::Vector3d::Zero()}, home, q),
            IkStatus::kSingular);
  EXPECT_TRUE(finiteAndWithin(model, q));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ik.solve({Eigen::Vector3d(nan, 0, 0.2)}, home, q), IkStatus::kOutOfReach);
  EXPECT_TRUE(finiteAndWithin(model, q));
  JointVector bad_seed = home;
  bad_seed(2) = nan;
  EXPECT_EQ(ik.solve({Eigen::Vector3d(0.4, 0, 0.2)}, bad_seed, q), IkStatus::kNoConvergence);
  EXPECT_TRUE(finiteAndWithin(model, q));
}

TEST_F(DobDpfArm, AnIterationLimitTooShortForTheMoveIsNoConvergenceNotASolution) {
  NumericIkOptions options;
  options.max_iterations = 2;
  const NumericIk short_ik(model, IkTask::kPositionAndDirection, options);
  const CartesianTarget t{Eigen::Vector3d(0.3, 0.0, 0.2)};
  JointVector q;
  NumericIkReport report;
  EXPECT_EQ(short_ik.solve(t, home, q, report), IkStatus::kNoConvergence);
  EXPECT_EQ(report.iterations, 2);
  EXPECT_TRUE(finiteAndWithin(model, q));
  // Two iterations got closer than the seed was, and the default limit gets there.
  EXPECT_LT(report.position_error_m, (ik.forward(home).translation() - t.position).norm());
  EXPECT_EQ(ik.solve(t, home, q), IkStatus::kOk);
}

TEST(IkTaskName, TheConfigNamesMapToTheTasksAndOthersAreRefused) {
  EXPECT_EQ(ikTaskFromName("position"), IkTask::kPosition);
  EXPECT_EQ(ikTaskFromName("position_and_direction"), IkTask::kPositionAndDirection);
  EXPECT_FALSE(ikTaskFromName("Position").has_value());
  EXPECT_FALSE(ikTaskFromName("").has_value());
}

// The solver stops within 1e-10 m of the target; through the inverse Jacobian (at most
// about 30 rad/m for these targets, the elbow bent 0.6 rad or more) that is a few 1e-9
// rad, and the analytic acos adds a few 1e-16.
constexpr double kTwoLinkAgreementRad = 1e-8;

// The planar arm: l1 and l2 from its URDF, elbow 0..170 deg.
class PlanarArm : public ::testing::Test {
 protected:
  RobotDescription description = loadRobotDescription(kSrc + "/configs/robots/planar_2link.urdf");
  double l1 = description.joints[1].origin.translation().norm();
  double l2 = description.flange.translation().norm();

  // The textbook 2-link IK in the base x-z plane (positive angles counterclockwise with
  // x to the right and z up); `elbow_sign` picks the branch.
  JointVector analyticIk(const Eigen::Vector3d& p, double elbow_sign) const {
    const double c2 = (p.x() * p.x() + p.z() * p.z() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    JointVector q(2);
    q(1) = elbow_sign * std::acos(std::clamp(c2, -1.0, 1.0));
    q(0) = std::atan2(p.z(), p.x()) - std::atan2(l2 * std::sin(q(1)), l1 + l2 * std::cos(q(1)));
    q(0) = std::remainder(q(0), 2 * M_PI);
    return q;
  }
  struct BranchResult {
    double worst_q = 0.0;
    double worst_p = 0.0;
    int worst_iterations = 0;
  };
  // Targets from joint angles inside the limits, away from the stretched and folded
  // singularities; seeds within 0.4 rad of the branch's solution, on its side.
  BranchResult solveAroundBranch(const NumericIk& ik, double elbow_sign, uint64_t rng_seed) const {
    Rng rng(rng_seed);
    BranchResult r;
    for (int trial = 0; trial < 300; ++trial) {
      JointVector truth(2);
      truth << -1.8 + 3.6 * rng.uniform(), elbow_sign * (0.6 + 2.2 * rng.uniform());
      const Eigen::Vector3d p = ik.forward(truth).translation();
      JointVector seed = truth;
      for (int i = 0; i < 2; ++i) seed(i) += -0.4 + 0.8 * rng.uniform();
      JointVector q;
      NumericIkReport report;
      EXPECT_EQ(ik.solve({p}, seed, q, report), IkStatus::kOk) << "trial " << trial;
      r.worst_q = std::max(r.worst_q, (q - analyticIk(p, elbow_sign)).cwiseAbs().maxCoeff());
      r.worst_p = std::max(r.worst_p, (ik.forward(q).translation() - p).norm());
      r.worst_iterations = std::max(r.worst_iterations, report.iterations);
    }
    return r;
  }
  Eigen::Vector3d textbookFk(const JointVector& q) const {
    return {l1 * std::cos(q(0)) + l2 * std::cos(q(0) + q(1)), 0.0,
            l1 * std::sin(q(0)) + l2 * std::sin(q(0) + q(1))};
  }
};

TEST_F(PlanarArm, TheUrdfIsTheTextbookTwoLinkArmInTheVerticalXzPlane) {
  EXPECT_NEAR(l1, 0.25, 1e-12);
  EXPECT_NEAR(l2, 0.25, 1e-12);
  const RigidBodyModel model(description);
  Rng rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    JointVector q(2);
    q << -2.0 + 4.0 * rng.uniform(), 2.9 * rng.uniform();
    EXPECT_LT((model.flangePose(q).translation() - textbookFk(q)).norm(), 1e-14);
  }
  // Gravity along -z loads the shoulder when the arm is horizontal, not when it hangs.
  EXPECT_GT(std::abs(model.gravityTorque(JointVector::Zero(2))(0)), 6.0);
  JointVector down(2);
  down << -M_PI / 2, 0.0;
  EXPECT_LT(model.gravityTorque(down).norm(), 1e-12);
}

TEST_F(PlanarArm, MatchesTheAnalyticSolutionOnTheElbowBranchItsLimitsAllow) {
  const RigidBodyModel model(description);
  const NumericIk ik(model, IkTask::kPosition);
  const BranchResult r = solveAroundBranch(ik, 1.0, 12);
  RecordProperty("worst_joint_difference_rad", sci(r.worst_q));
  RecordProperty("worst_position_error_m", sci(r.worst_p));
  RecordProperty("worst_iterations", r.worst_iterations);
  EXPECT_LT(r.worst_q, kTwoLinkAgreementRad);
  EXPECT_LT(r.worst_p, 1e-10);
  EXPECT_LE(r.worst_iterations, 12);
}

TEST_F(PlanarArm, TheSeedChoosesTheElbowBranchWhenTheLimitsAllowBoth) {
  RobotDescription both = description;
  both.joints[1].lower = -both.joints[1].upper;
  const RigidBodyModel model(both);
  const NumericIk ik(model, IkTask::kPosition);
  for (const double elbow : {1.0, -1.0}) {
    const BranchResult r = solveAroundBranch(ik, elbow, 13);
    RecordProperty(elbow > 0 ? "positive_elbow_worst_rad" : "negative_elbow_worst_rad",
                   sci(r.worst_q));
    EXPECT_LT(r.worst_q, kTwoLinkAgreementRad) << "elbow sign " << elbow;
    EXPECT_LT(r.worst_p, 1e-10) << "elbow sign " << elbow;
    EXPECT_LE(r.worst_iterations, 12) << "elbow sign " << elbow;
  }
  // Beyond reach the arm stretches out, where the branches meet, and is not thrown from
  // one to the other for the rest of its iterations.
  for (const double elbow : {0.5, -0.5}) {
    JointVector seed(2), q;
    seed << 0.3, elbow;
    NumericIkReport report;
    EXPECT_EQ(ik.solve({Eigen::Vector3d(0.6, 0.0, 0.0)}, seed, q, report), IkStatus::kOutOfReach);
    EXPECT_LT(report.iterations, 20);
    EXPECT_NEAR(report.position_error_m, 0.6 - model.reach(), 1e-4);
  }
}

TEST_F(PlanarArm, TargetsWhoseOnlySolutionsBreakAJointLimitAreNotSolved) {
  const RigidBodyModel model(description);
  const NumericIk ik(model, IkTask::kPosition);
  // 30 mm from the shoulder: the elbow would fold past 170 deg on either branch. Down
  // and behind the shoulder: its elbow-positive solution turns the shoulder past 120 deg.
  const Eigen::Vector3d close(0.03, 0.0, 0.0);
  const Eigen::Vector3d behind(0.4 * std::cos(-5 * M_PI / 6), 0.0, 0.4 * std::sin(-5 * M_PI / 6));
  EXPECT_GT(std::abs(analyticIk(close, 1.0)(1)), model.upperLimits()(1));
  EXPECT_GT(std::abs(analyticIk(behind, 1.0)(0)), model.upperLimits()(0));
  for (const Eigen::Vector3d& p : {close, behind}) {
    JointVector seed(2), q;
    seed << 0.5, 2.0;
    const IkStatus status = ik.solve({p}, seed, q);
    EXPECT_NE(status, IkStatus::kOk) << p.transpose();
    EXPECT_EQ(status, IkStatus::kOutOfReach) << p.transpose();
    EXPECT_TRUE(finiteAndWithin(model, q)) << q.transpose();
  }
}

TEST_F(PlanarArm, OutOfReachTargetsAreNotSolvedAndLeaveNoNaN) {
  const RigidBodyModel model(description);
  const NumericIk ik(model, IkTask::kPosition);
  // Beyond the 0.5 m reach, off the arm's plane, and absurdly far.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.6, 0.0, 0.1), Eigen::Vector3d(0.3, 0.05, 0.1),
                                   Eigen::Vector3d(1e6, 0.0, -1e6)}) {
    JointVector seed(2), q;
    seed << 0.2, 1.0;
    NumericIkReport report;
    EXPECT_EQ(ik.solve({p}, seed, q, report), IkStatus::kOutOfReach) << p.transpose();
    EXPECT_TRUE(finiteAndWithin(model, q)) << q.transpose();
    EXPECT_LT(report.iterations, 100) << "found out before the iteration limit";
  }
}

TEST_F(PlanarArm, ATargetReachedOnlyStretchedIsReportedSingular) {
  // The one solution is the singular pose itself: the damped iteration approaches it
  // ever more slowly and runs out of iterations there.
  const RigidBodyModel model(description);
  const NumericIk ik(model, IkTask::kPosition);
  JointVector seed(2), q;
  seed << 0.3, 0.5;
  NumericIkReport report;
  EXPECT_EQ(ik.solve({Eigen::Vector3d(l1 + l2, 0.0, 0.0)}, seed, q, report), IkStatus::kSingular);
  EXPECT_TRUE(finiteAndWithin(model, q));
  EXPECT_LT(report.position_error_m, 1e-4);
  EXPECT_LT(report.min_singular_value_m, 0.02 * model.reach());
}

TEST_F(PlanarArm, ASeedAtTheStretchedSingularityStillReachesATargetInside) {
  // Stretched along the target's direction the Jacobian has no radial column: the
  // damped step alone cannot pull the hand in, and the elbow must bend.
  const RigidBodyModel model(description);
  const NumericIk ik(model, IkTask::kPosition);
  const Eigen::Vector3d p(0.3, 0.0, 0.1);
  JointVector seed(2), q;
  seed << std::atan2(p.z(), p.x()), 0.0;
  NumericIkReport report;
  ASSERT_EQ(ik.solve({p}, seed, q, report), IkStatus::kOk);
  RecordProperty("iterations", report.iterations);
  EXPECT_LT((q - analyticIk(p, 1.0)).cwiseAbs().maxCoeff(), kTwoLinkAgreementRad);
}

}  // namespace
}  // namespace hil::ctl
