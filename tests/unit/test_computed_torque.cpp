// The DFF paper's laws on the RV-2AJ's nominal model: CTC gives the designed error
// dynamics e'' + Kv e' + Kp e = 0 when the model is the plant (eq. 16); DFF's table is
// the model on the desired path and its gains the servo's at each joint's largest
// inertia (eqs. 18-20); eq. 21's quintic line starts and ends at rest.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/control/ctc_law.h"
#include "hil/ctl/control/dff_law.h"
#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/ctl/trajectory/path_program.h"
#include "plan_samples.h"

namespace hil::ctl {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

struct Rv2aj {
  ControllerConfig cfg = loadControllerConfig(kSrc + "/configs/controller/rv2aj_ctc.yaml");
  RigidBodyModel model{cfg.robot, cfg.gravity};
  std::unique_ptr<InverseKinematics> ik = cfg.kinematics(model);
  HandshakeInfo hs;
  JointVector home() const {
    JointVector q(5);
    q << -0.3217505544, 0.8440402539, 1.3555889766, 0.9419634231, 0.0;
    return q;
  }
  // From home (the line's start, P0) to P1 of the experiment, at period T.
  Plan quinticLine(double duration_s, double T) const {
    PathProgram prog;
    Segment line;
    line.type = Segment::Type::kQuintic;
    line.to = kP1;
    line.duration_s = duration_s;
    prog.segments = {line};
    return planProgram(prog, *ik, home(), 1, T);
  }
  static inline const Eigen::Vector3d kP1{0.25, 0.15, 0.20};
};

// M(q) qdd = tau - RNEA(q, qd, 0): the model's own forward dynamics, by its columns.
JointVector forwardDynamics(const RigidBodyModel& m, const JointVector& q, const JointVector& qd,
                            const JointVector& tau) {
  const int n = m.dof();
  const JointVector zero = JointVector::Zero(n);
  const JointVector bias = m.inverseDynamics(q, qd, zero);
  const JointVector g = m.gravityTorque(q);
  Eigen::MatrixXd mass(n, n);
  for (int j = 0; j < n; ++j) {
    JointVector e = zero;
    e(j) = 1.0;
    mass.col(j) = m.inverseDynamics(q, zero, e) - g;
  }
  return mass.ldlt().solve((tau - bias).eval());
}

TEST(ComputedTorque, OnAPerfectModelTheErrorDecaysAsDesigned) {
  Rv2aj r;
  const double omega = 40.0, dt = 2e-5;
  const LawSetup setup{r.hs, r.model, *r.ik, dt};
  CtcLaw law({omega, 1.0, 0.0}, 0, setup);
  JointVector q = r.home(), qd = JointVector::Zero(5);
  ReferenceSample ref;
  ref.q = r.home();
  ref.qd = ref.qdd = JointVector::Zero(5);
  const JointVector e0 = JointVector::Constant(5, 0.01);  // 10 mrad on every joint
  q -= e0;
  const hil_arm::RobotState fb{};
  law.reset({0, q, fb});
  const JointVector zero = JointVector::Zero(5);
  // Critically damped: e(t) = e0 (1 + w t) exp(-w t), sampled at w t = 1, 2, 4.
  const int steps = static_cast<int>(std::lround(4.0 / omega / dt));
  for (int k = 1; k <= steps; ++k) {
    const JointVector tau = law.update({{0, q, fb}, ref, zero, static_cast<size_t>(k)});
    qd += dt * forwardDynamics(r.model, q, qd, tau);  // semi-implicit Euler
    q += dt * qd;
    const double wt = omega * dt * k;
    if (k % (steps / 4) == 0 && std::lround(wt) != 3) {
      const double want = (1.0 + wt) * std::exp(-wt);
      for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR((ref.q(i) - q(i)) / e0(i), want, 0.03 * want) << "joint " << i << " w t " << wt;
      }
    }
  }
}

// One sample of compute time: each torque is the undelayed law's of the sample before
// (the first, its own).
TEST(ComputedTorque, WithAComputeDelayEachTorqueIsThePreviousSamplesOwn) {
  Rv2aj r;
  const LawSetup setup{r.hs, r.model, *r.ik, 1e-3};
  CtcLaw prompt({300.0, 1.0, 0.0}, 0, setup), late({300.0, 1.0, 0.0}, 1, setup);
  ReferenceSample ref;
  ref.q = r.home();
  ref.qd = ref.qdd = JointVector::Zero(5);
  const hil_arm::RobotState fb{};
  const JointVector zero = JointVector::Zero(5);
  JointVector q = r.home() - JointVector::Constant(5, 1e-3);
  prompt.reset({0, q, fb});
  late.reset({0, q, fb});
  JointVector before;
  for (size_t k = 0; k < 4; ++k) {
    q += JointVector::Constant(5, 2e-4);  // it moves: each sample's torque differs
    const JointVector now = prompt.update({{0, q, fb}, ref, zero, k});
    const JointVector sent = late.update({{0, q, fb}, ref, zero, k});
    EXPECT_EQ(sent, k == 0 ? now : before) << "sample " << k;
    if (k > 0) {
      EXPECT_NE(sent, now) << "sample " << k;
    }
    before = now;
  }
}

TEST(DynamicFeedforward, ItsTableIsTheModelOnTheDesiredPathAndItsGainsTheLargestInertia) {
  Rv2aj r;
  const Plan plan = r.quinticLine(0.5, 1e-3);
  DffLaw law({300.0, 1.0, 0.0}, DffServo::kPeakInertia, {r.hs, r.model, *r.ik, 1e-3});
  law.prepare(plan);
  const std::vector<ReferenceSample> samples = test::samplesOf(plan);
  ASSERT_EQ(samples.size(), plan.cycles);
  const JointVector zero = JointVector::Zero(5);
  JointVector largest = zero;
  for (size_t k = 0; k < samples.size(); ++k) {
    const ReferenceSample& s = samples[k];
    EXPECT_EQ(law.feedforward(s), r.model.inverseDynamics(s.q, s.qd, s.qdd)) << k;
    // M_jj by a unit acceleration of joint j alone, less gravity.
    for (int j = 0; j < 5; ++j) {
      JointVector e = zero;
      e(j) = 1.0;
      largest(j) = std::max(
          largest(j), (r.model.inverseDynamics(s.q, zero, e) - r.model.gravityTorque(s.q))(j));
    }
  }
  EXPECT_EQ(law.inertia(), largest);
  EXPECT_GT(law.inertia()(0), 0.1);  // the waist carries the arm
  // On the planned angles, at rest (the first velocity estimate): the table plus the
  // velocity term, Kv~ = 2 omega D (critically damped).
  const hil_arm::RobotState fb{};
  const ReferenceSample& s0 = samples[0];
  law.reset({0, s0.q, fb});
  const JointVector& tau = law.update({{0, s0.q, fb}, s0, zero, 0});
  const JointVector want = law.feedforward(s0) + 600.0 * s0.qd.cwiseProduct(law.inertia());
  EXPECT_LT((tau - want).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(s0.qd.cwiseAbs().maxCoeff(), 0.0);
}

// The variant (seed 001's DFF read as M(q_d)-scaled PD on the desired state): off the
// path by a joint error E, tau = M(q_d) (qdd_d + Kv E' + Kp E) + V(q_d, qd_d) + G(q_d),
// which differs from the constant-gain form by M(q_d) against the diagonal peak inertia.
TEST(DynamicFeedforward, TheMassMatrixVariantScalesThePdByMOnTheDesiredPath) {
  Rv2aj r;
  const Plan plan = r.quinticLine(0.5, 1e-3);
  const LawSetup setup{r.hs, r.model, *r.ik, 1e-3};
  DffLaw variant({300.0, 1.0, 0.0}, DffServo::kMassMatrix, setup);
  DffLaw table({300.0, 1.0, 0.0}, DffServo::kPeakInertia, setup);
  variant.prepare(plan);
  table.prepare(plan);
  const std::vector<ReferenceSample> samples = test::samplesOf(plan);
  const ReferenceSample& s = samples[samples.size() / 2];  // mid-line: moving
  const JointVector e = JointVector::Constant(5, 1e-3), zero = JointVector::Zero(5);
  const JointVector q = s.q - e;
  const hil_arm::RobotState fb{};
  variant.reset({0, q, fb});
  table.reset({0, q, fb});
  // At rest by the first velocity estimate: E' = qd_d.
  const JointVector tau = variant.update({{0, q, fb}, s, zero, 0});
  const JointVector a = s.qdd + 300.0 * 300.0 * e + 600.0 * s.qd;
  const JointVector want = r.model.inverseDynamics(s.q, s.qd, a);
  EXPECT_LT((tau - want).cwiseAbs().maxCoeff(), 1e-9 * want.cwiseAbs().maxCoeff());
  const JointVector other = table.update({{0, q, fb}, s, zero, 0});
  EXPECT_GT((tau - other).cwiseAbs().maxCoeff(), 1e-3 * want.cwiseAbs().maxCoeff());
}

TEST(QuinticLine, StartsAndEndsAtRestOnAStraightLine) {
  Rv2aj r;
  const double T = 1e-3;
  const Plan plan = r.quinticLine(2.0, T);
  const Eigen::Vector3d p1 = Rv2aj::kP1;
  const Eigen::Vector3d p0 = r.model.flangePose(r.home()).translation(), d = p1 - p0;
  EXPECT_LT((p0 - Eigen::Vector3d(0.30, -0.10, 0.30)).norm(), 1e-9);  // home is P0
  const std::vector<ReferenceSample> s = test::samplesOf(plan);
  ASSERT_GE(s.size(), 2000u);
  EXPECT_LT((s[1999].cartesian - p1).norm(), 1e-12);
  EXPECT_LT((s[0].cartesian - p0).norm(), 1e-5);  // one period in: 10 u^3 of the way
  EXPECT_LT(s[0].cartesian_velocity.norm(), 1e-4);
  EXPECT_LT(s[1999].cartesian_velocity.norm(), 1e-12);
  // Peak speed 15/8 |d| / T at the middle; every sample on the line.
  EXPECT_NEAR(s[999].cartesian_velocity.norm(), 1.875 * d.norm() / 2.0, 1e-5);
  for (const ReferenceSample& x : s) {
    EXPECT_LT((x.cartesian - p0).cross(d.normalized()).norm(), 1e-12);
  }
  // Acceleration zero at both ends (the velocity's first differences), 10/sqrt(3) |d|/T^2
  // at its peak (u = 0.211).
  const double a_start = (s[1].cartesian_velocity - s[0].cartesian_velocity).norm() / T;
  const double a_end = (s[1999].cartesian_velocity - s[1998].cartesian_velocity).norm() / T;
  EXPECT_LT(a_start, 0.01);
  EXPECT_LT(a_end, 0.01);
  EXPECT_NEAR((s[422].cartesian_velocity - s[421].cartesian_velocity).norm() / T,
              10.0 / std::sqrt(3.0) * d.norm() / 4.0, 0.01);
  // The joints follow: the IK's solution ends where the line does.
  EXPECT_LT((r.model.flangePose(s[1999].q).translation() - p1).norm(), 1e-7);
}

}  // namespace
}  // namespace hil::ctl
