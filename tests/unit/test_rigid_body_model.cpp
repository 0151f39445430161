// The controller's Newton-Euler model against analytic identities, and against the
// emulator's (independent, Bullet-based) gravity torque for the same nominal robot; its
// flange Jacobian against finite differences of the flange pose.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/model/rigid_body_model.h"
#include "hil/robot/robot_description.h"
#include "hil/util/rng.h"

namespace hil {
namespace {

const std::string kUrdf = std::string(HIL_SOURCE_DIR) + "/configs/robots/dobdpf_5dof.urdf";
const std::string kPlanarUrdf = std::string(HIL_SOURCE_DIR) + "/configs/robots/planar_2link.urdf";

double potentialEnergy(const RobotDescription& d, const JointVector& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  double v = 0.0;
  for (size_t i = 0; i < d.dof(); ++i) {
    t = t * d.joints[i].origin *
        Eigen::AngleAxisd(q(static_cast<Eigen::Index>(i)), d.joints[i].axis);
    v += d.links[i].mass * 9.81 * (t * d.links[i].com).z();
  }
  return v;
}

JointVector randomQ(Rng& rng) {
  JointVector q(5);
  for (int i = 0; i < 5; ++i) q(i) = -1.5 + 3.0 * rng.uniform();
  return q;
}

TEST(RigidBodyModel, GravityTorqueIsTheGradientOfPotentialEnergy) {
  const RobotDescription d = loadRobotDescription(kUrdf);
  const RigidBodyModel m(d);
  Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = randomQ(rng);
    const JointVector g = m.gravityTorque(q);
    for (int i = 0; i < 5; ++i) {
      JointVector a = q, b = q;
      a(i) += 1e-6;
      b(i) -= 1e-6;
      EXPECT_NEAR(g(i), (potentialEnergy(d, a) - potentialEnergy(d, b)) / 2e-6, 1e-6);
    }
  }
}

TEST(RigidBodyModel, MassMatrixIsSymmetricPositiveDefiniteAndCoriolisIsPassive) {
  const RobotDescription d = loadRobotDescription(kUrdf);
  const RigidBodyModel m(d);
  Rng rng(2);
  auto massMatrix = [&](const JointVector& q) {
    Eigen::MatrixXd M(5, 5);
    const JointVector zero = JointVector::Zero(5);
    const JointVector g = m.gravityTorque(q);
    for (int i = 0; i < 5; ++i) {
      JointVector e = zero;
      e(i) = 1.0;
      M.col(i) = m.inverseDynamics(q, zero, e) - g;
    }
    return M;
  };
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = randomQ(rng);
    JointVector qd(5);
    for (int i = 0; i < 5; ++i) qd(i) = -1.0 + 2.0 * rng.uniform();
    const Eigen::MatrixXd M = massMatrix(q);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
    // Power balance of the velocity terms: qd' c(q, qd) = 1/2 qd' dM/dt qd.
    const JointVector c = m.inverseDynamics(q, qd, JointVector::Zero(5)) - m.gravityTorque(q);
    const double h = 1e-6;
    const Eigen::MatrixXd Mdot = (massMatrix(q + h * qd) - massMatrix(q - h * qd)) / (2 * h);
    EXPECT_NEAR(qd.dot(c), 0.5 * qd.dot(Mdot * qd), 1e-6);
  }
}

TEST(RigidBodyModel, AgreesWithTheEmulatorPlantOnGravityAndFlangePose) {
  emu::EmulatorConfig cfg =
      emu::loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  emu::ArmPlant plant(cfg.plant);  // nominal: no as-built deviations
  const RigidBodyModel m(cfg.plant.robot);
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = randomQ(rng);
    emu::PlantState s;
    for (int i = 0; i < 5; ++i) s.q[static_cast<size_t>(i)] = q(i);
    const emu::JointArray g = plant.gravityTorque(s);
    const JointVector gm = m.gravityTorque(q);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(g[static_cast<size_t>(i)], gm(i), 1e-9);
    EXPECT_LT((plant.flange(s).position - m.flangePose(q).translation()).norm(), 1e-12);
  }
}

// The controller's inverse dynamics against the emulator's forward dynamics (Bullet's
// articulated-body solve, written independently): the torque the model asks for a chosen
// acceleration makes the plant accelerate so, on both arms (rigid joints, no gear, no
// armature, no friction).
double worstInverseDynamicsError(const std::string& urdf, uint64_t seed) {
  emu::PlantModel pm;
  pm.robot = loadRobotDescription(urdf);
  for (size_t i = 0; i < pm.robot.dof(); ++i) {
    emu::JointDriveTrain j;
    j.kind = emu::JointDriveTrain::Kind::kRigid;
    j.gear_ratio = 1.0;
    j.rotor_inertia = 1e-12;
    j.brake = false;
    pm.joints.push_back(j);
  }
  pm.substep = 1e-4;
  pm.substeps_per_period = 1;
  // Euler's s.qdd is the acceleration at the step's start state (Verlet's, at its end).
  pm.integrator = emu::PlantModel::Integrator::kSemiImplicitEuler;
  pm.period_ns = 100'000;
  emu::ArmPlant plant(pm);
  const RigidBodyModel m(pm.robot);
  const int n = m.dof();
  Rng rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(n), qd(n), qdd(n);
    emu::PlantState s;
    emu::PlantInput in;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      q(i) = m.lowerLimits()(i) +
             (m.upperLimits()(i) - m.lowerLimits()(i)) * (0.1 + 0.8 * rng.uniform());
      qd(i) = -1.0 + 2.0 * rng.uniform();
      qdd(i) = -5.0 + 10.0 * rng.uniform();
      s.q[k] = s.phi[k] = q(i);
      s.qd[k] = s.phid[k] = qd(i);
    }
    const JointVector tau = m.inverseDynamics(q, qd, qdd);
    for (int i = 0; i < n; ++i) in.motor_torque_target[static_cast<size_t>(i)] = tau(i);
    plant.step(in, s);  // s.qdd: the acceleration of the substep, from its start state
    for (int i = 0; i < n; ++i) {
      worst = std::max(worst, std::abs(s.qdd[static_cast<size_t>(i)] - qdd(i)));
    }
  }
  return worst;
}

TEST(RigidBodyModel, ItsInverseDynamicsAreThePlantsForwardDynamicsOnAllThreeArms) {
  const double dobdpf = worstInverseDynamicsError(kUrdf, 11);
  const double planar = worstInverseDynamicsError(kPlanarUrdf, 12);
  const double rv2aj =
      worstInverseDynamicsError(std::string(HIL_SOURCE_DIR) + "/configs/robots/rv2aj.urdf", 13);
  std::fprintf(stderr,
               "worst qdd difference: %.3g (DOB-DPF arm), %.3g (2-link), %.3g (RV-2AJ) rad/s^2\n",
               dobdpf, planar, rv2aj);
  EXPECT_LT(dobdpf, 1e-6);  // rad/s^2, of accelerations up to 5 rad/s^2
  EXPECT_LT(planar, 1e-6);
  EXPECT_LT(rv2aj, 1e-6);  // M, C and G of the DFF paper's eq. 10 all enter
}

// Worst difference between the Jacobian and central differences of the flange pose (the
// angular rows from the rotation R(q + h e_i) R(q - h e_i)^T as a rotation vector).
double worstJacobianError(const RobotDescription& d, uint64_t seed) {
  const RigidBodyModel m(d);
  const int n = m.dof();
  Rng rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(n);
    for (int i = 0; i < n; ++i)
      q(i) = m.lowerLimits()(i) + (m.upperLimits()(i) - m.lowerLimits()(i)) * rng.uniform();
    const FlangeJacobian j = m.flangeJacobian(q);
    EXPECT_EQ(j.cols(), n);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      JointVector a = q, b = q;
      a(i) += h;
      b(i) -= h;
      const Eigen::Isometry3d ta = m.flangePose(a), tb = m.flangePose(b);
      const Eigen::AngleAxisd turn(ta.linear() * tb.linear().transpose());
      Eigen::Matrix<double, 6, 1> fd;
      fd << (ta.translation() - tb.translation()) / (2 * h), turn.angle() * turn.axis() / (2 * h);
      worst = std::max(worst, (j.col(i) - fd).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

TEST(RigidBodyModel, FlangeJacobianIsTheDerivativeOfTheFlangePoseOnBothArms) {
  EXPECT_LT(worstJacobianError(loadRobotDescription(kUrdf), 4), 1e-8);
  EXPECT_LT(worstJacobianError(loadRobotDescription(kPlanarUrdf), 5), 1e-8);
}

TEST(RigidBodyModel, PoseWithJacobianIsThePoseAlone) {
  const RigidBodyModel m(loadRobotDescription(kUrdf));
  Rng rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = randomQ(rng);
    FlangeJacobian j;
    const Eigen::Isometry3d both = m.flangePose(q, j), alone = m.flangePose(q);
    EXPECT_LT((both.matrix() - alone.matrix()).norm(), 1e-15);
    EXPECT_LT((j - m.flangeJacobian(q)).norm(), 1e-15);
  }
}

TEST(RigidBodyModel, JointLimitsAndReachComeFromTheUrdf) {
  const RobotDescription d = loadRobotDescription(kPlanarUrdf);
  const RigidBodyModel m(d);
  ASSERT_EQ(m.lowerLimits().size(), 2);
  ASSERT_EQ(m.upperLimits().size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(m.lowerLimits()(i), d.joints[static_cast<size_t>(i)].lower);
    EXPECT_EQ(m.upperLimits()(i), d.joints[static_cast<size_t>(i)].upper);
  }
  // l1 + l2; the stretched arm's flange is exactly that far from joint 1.
  EXPECT_NEAR(m.reach(), 0.5, 1e-12);
  EXPECT_NEAR(m.flangePose(JointVector::Zero(2)).translation().norm(), m.reach(), 1e-12);
}

}  // namespace
}  // namespace hil
