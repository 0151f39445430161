// The NC kernel's plan: interpolator + IK + profiler, checked with forward kinematics.
#include <gtest/gtest.h>

#include "dobdpf_kinematics.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/trajectory/path_program.h"
#include "plan_samples.h"

namespace hil::ctl {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

class Plan_ : public ::testing::Test {
 protected:
  test::DobDpfKinematics arm;
  const PaperIk& ik = arm.ik;
  const PaperIk& kin = arm.ik;
  // The home pose: the paper's start point (300, 0, 100) mm, tool down.
  const JointVector start = [this] {
    JointVector q;
    EXPECT_EQ(ik.solve({0.3, 0.0, 0.1}, {0, 0, -1}, q), IkStatus::kOk);
    return q;
  }();
};

TEST_F(Plan_, TheCircleWindowLiesOnTheCircleAndTakesCircumferenceOverFeed) {
  const PathProgram prog = loadProgram(kSrc + "/configs/experiments/circle.yaml");
  const int m = 100;
  const Plan plan = planProgram(prog, ik, start, m, 1e-3);
  const std::vector<ReferenceSample> samples = test::samplesOf(plan);
  ASSERT_EQ(plan.windows.size(), 1u);
  const PlannedWindow& w = plan.windows[0];
  const Segment& c = prog.segments[static_cast<size_t>(w.segment)];
  // Window = circle duration minus the profiler's ramp.
  const double circle_samples = 2 * M_PI * c.radius / c.feed / 1e-3;
  EXPECT_NEAR(static_cast<double>(w.last_sample - w.first_sample + 1), circle_samples - m, 2.0);
  double worst = 0.0;
  for (size_t k = w.first_sample; k <= w.last_sample; ++k) {
    const Eigen::Vector3d p = kin.forward(samples[k].q).translation() - c.center;
    worst = std::max(worst, std::hypot(std::hypot(p.x(), p.y()) - c.radius, p.z()));
  }
  // Averaging m points of the arc pulls the path inwards by about r (m T v / r)^2 / 24.
  const double chord = c.radius * std::pow(m * 1e-3 * c.feed / c.radius, 2) / 24.0;
  EXPECT_LT(worst, chord * 1.5 + 1e-7);
  // The plan ends at rest.
  EXPECT_LT(samples.back().qd.norm(), 1e-9);
}

// p(t) = p0 + stroke (1 - cos(2 pi t / T)) / 2: the far end at T/2, back at T, its
// velocity the analytic derivative, from rest to rest.
TEST_F(Plan_, ACosineStrokeGoesOutAndBackWithItsAnalyticVelocity) {
  PathProgram prog;
  Segment c;
  c.type = Segment::Type::kCosine;
  c.stroke = {0.0, 0.0, 0.02};
  c.period_s = 2.0;
  c.cycles = 2.0;
  prog.segments = {c};
  const double T = 1e-3;
  const Plan plan = planProgram(prog, ik, start, 20, T);
  const std::vector<ReferenceSample> samples = test::samplesOf(plan);
  const Eigen::Vector3d p0 = kin.forward(start).translation();
  ASSERT_GE(samples.size(), 4000u);
  EXPECT_NEAR((samples[999].cartesian - p0 - c.stroke).norm(), 0.0, 1e-12);  // t = 1 s
  EXPECT_NEAR((samples[1999].cartesian - p0).norm(), 0.0, 1e-12);            // t = 2 s
  EXPECT_NEAR((samples[3999].cartesian - p0).norm(), 0.0, 1e-12);
  double worst = 0.0;
  for (size_t k = 1; k + 1 < 4000; ++k) {
    const Eigen::Vector3d d = (samples[k + 1].cartesian - samples[k - 1].cartesian) / (2.0 * T);
    worst = std::max(worst, (d - samples[k].cartesian_velocity).norm());
  }
  // Central differences are off by v_max (w T)^2 / 6 = 0.031 m/s x 1.6e-6 = 5.2e-8 m/s.
  EXPECT_LT(worst, 5.5e-8);
  EXPECT_NEAR(samples[499].cartesian_velocity.z(), 0.02 * M_PI / 2.0, 1e-12);  // t = 0.5 s
  EXPECT_LT(samples[3999].cartesian_velocity.norm(), 1e-12);
}

TEST_F(Plan_, UnreachableTargetsAndOffCircleStartsAreRefusedWithTheSegment) {
  PathProgram far;
  Segment s;
  s.type = Segment::Type::kLinear;
  s.to = Eigen::Vector3d(1.5, 0, 0.2);
  far.segments.push_back(s);
  try {
    planProgram(far, ik, start, 10, 1e-3);
    FAIL() << "planned an unreachable move";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1"), std::string::npos) << e.what();
  }
  PathProgram circle;
  Segment c;
  c.type = Segment::Type::kCircle;
  c.center = Eigen::Vector3d(0.4, 0, 0.2);
  c.radius = 0.1;
  circle.segments.push_back(c);
  EXPECT_THROW(planProgram(circle, ik, start, 10, 1e-3), std::runtime_error);
}

TEST_F(Plan_, AHoldKeepsAnyPoseAndAMoveRefusesAnotherIkBranch) {
  PathProgram hold;
  Segment d;
  d.type = Segment::Type::kDwell;
  d.duration_s = 0.2;
  hold.segments.push_back(d);
  JointVector up(5);
  up << 0.0, 1.5708, 1.5708, 0.0, 0.0;  // forearm up, tool forward: off the IK's branch
  const Plan plan = planProgram(hold, ik, up, 10, 1e-3);
  const std::vector<ReferenceSample> samples = test::samplesOf(plan);
  for (const ReferenceSample& r : samples) EXPECT_LT((r.q - up).norm(), 1e-12);
  PathProgram move = hold;
  Segment l;
  l.type = Segment::Type::kLinear;
  l.to = kin.forward(up).translation() + Eigen::Vector3d(0.01, 0, 0);
  l.tool_dir = kin.forward(up).linear().col(2);
  move.segments.push_back(l);
  JointVector q_ik;
  ASSERT_EQ(ik.solve(kin.forward(up).translation(), l.tool_dir, q_ik), IkStatus::kOk);
  if ((q_ik - up).cwiseAbs().maxCoeff() > 0.01) {
    EXPECT_THROW(planProgram(move, ik, up, 10, 1e-3), std::runtime_error);
  }
}

}  // namespace
}  // namespace hil::ctl
