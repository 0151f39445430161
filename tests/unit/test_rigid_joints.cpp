// Rigid drive trains against analytic results: the armature in the pendulum's period and
// in a constant-torque start, the energy balance of a frictionless 2-link arm (alone and
// mixed with an elastic joint), Coulomb sticking and slipping, viscous terminal speed,
// the brake, a rigid arm's equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/plant/plant_model_error.h"

namespace hil::emu {
namespace {

constexpr double kG = 9.81, kM = 1.0, kL = 0.5, kIcom = 0.001;
constexpr double kIpivot = kM * kL * kL + kIcom;  // the pendulum about its axis

JointDriveTrain rigidJoint(double gear_ratio, double rotor_inertia) {
  JointDriveTrain j;
  j.kind = JointDriveTrain::Kind::kRigid;
  j.gear_ratio = gear_ratio;
  j.rotor_inertia = rotor_inertia;
  j.brake = false;
  return j;
}

PlantModel rigidPendulum(double gear_ratio, double rotor_inertia) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  m.joints = {rigidJoint(gear_ratio, rotor_inertia)};
  return m;
}

TEST(RigidJoints, PendulumPeriodIncludesTheArmature) {
  const double theta0 = 0.05;
  ArmPlant plant(rigidPendulum(10.0, 1e-3));  // B = 0.1 kg m^2
  PlantState s = plant.equilibrium({theta0}, 0.0);
  s.motor_torque[0] = 0.0;  // let it swing
  const double t0 = 2 * M_PI * std::sqrt((kIpivot + 0.1) / (kM * kG * kL));
  const double expected = t0 * (1 + theta0 * theta0 / 16.0);  // finite-amplitude correction
  std::vector<double> crossings;
  double prev = s.q[0];
  for (int k = 0; k < 12000; ++k) {
    plant.step(PlantInput{}, s);
    if (prev < 0.0 && s.q[0] >= 0.0) crossings.push_back((k - prev / (s.q[0] - prev)) * 1e-3);
    prev = s.q[0];
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured / expected, 1.0, 2e-3) << "measured " << measured << " s";
  EXPECT_EQ(s.phi[0], s.q[0]);  // the encoder reads the link
  EXPECT_EQ(s.phid[0], s.qd[0]);
}

TEST(RigidJoints, ConstantTorqueAcceleratesAtTorqueOverInertiaPlusArmature) {
  for (const auto integrator :
       {PlantModel::Integrator::kVerlet, PlantModel::Integrator::kSemiImplicitEuler}) {
    PlantModel m = rigidPendulum(10.0, 1e-3);
    m.gravity.setZero();
    m.integrator = integrator;
    ArmPlant plant(m);
    PlantState s;
    PlantInput in{};
    in.motor_torque_target[0] = 0.2;  // 2 N m at the joint
    const double alpha = 2.0 / (kIpivot + 0.1);
    plant.step(in, s);
    EXPECT_NEAR(s.qdd[0], alpha, 1e-12 * alpha);
    for (int k = 1; k < 1000; ++k) plant.step(in, s);
    const double n = 10000, h = 1e-4;
    EXPECT_NEAR(s.qd[0], alpha * n * h, 1e-10);
    if (integrator == PlantModel::Integrator::kVerlet) {
      EXPECT_NEAR(s.q[0], alpha * (n * h) * (n * h) / 2, 1e-10);  // exact for constant alpha
    } else {
      EXPECT_NEAR(s.q[0], alpha * h * h * n * (n + 1) / 2, 1e-10);  // Euler's q_N
    }
  }
}

// The link takes what the rotor does not: J_link qdd of the drive torque through the
// gear, less Coulomb friction while it slides (a joint-torque sensor's reading).
TEST(JointTorque, ARigidJointPassesTheLinkItsShareOfTheDriveTorque) {
  for (const double coulomb : {0.0, 0.5}) {
    PlantModel m = rigidPendulum(10.0, 1e-3);  // B = 0.1 kg m^2
    m.gravity.setZero();
    m.joints[0].coulomb_friction = coulomb;
    ArmPlant plant(m);
    PlantState s;
    PlantInput in{};
    in.motor_torque_target[0] = 0.2;  // 2 N m at the joint
    for (int k = 0; k < 10; ++k) plant.step(in, s);
    const double alpha = (2.0 - coulomb) / (kIpivot + 0.1);
    EXPECT_NEAR(s.qdd[0], alpha, 1e-9 * alpha) << "coulomb " << coulomb;
    EXPECT_NEAR(s.joint_torque[0], kIpivot * alpha, 1e-9) << "coulomb " << coulomb;
  }
}

// The planar arm of two_link.urdf: mass matrix, potential energy.
struct TwoLink {
  double m1 = 2.0, m2 = 1.0, l1 = 0.4, c1 = 0.2, c2 = 0.15, i1 = 0.03, i2 = 0.01;
  double b1 = 0.0, b2 = 0.0;  // armature of rigid joints

  Eigen::Matrix2d mass(double q2) const {
    const double m12 = i2 + m2 * (c2 * c2 + l1 * c2 * std::cos(q2));
    Eigen::Matrix2d m;
    m << i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * std::cos(q2)) + b1, m12,
        m12, i2 + m2 * c2 * c2 + b2;
    return m;
  }
  // Rotation about +y turns the link's x axis to (cos q, 0, -sin q): height -l sin q.
  double potential(double q1, double q2) const {
    return -kG * (m1 * c1 * std::sin(q1) + m2 * (l1 * std::sin(q1) + c2 * std::sin(q1 + q2)));
  }
  double energy(const PlantState& s) const {
    const Eigen::Vector2d qd(s.qd[0], s.qd[1]);
    return 0.5 * qd.dot(mass(s.q[1]) * qd) + potential(s.q[0], s.q[1]);
  }
};

PlantModel twoLink(double substep, JointDriveTrain j1, JointDriveTrain j2) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/two_link.urdf");
  for (auto& j : m.robot.joints) j.lower = -1e3, j.upper = 1e3;  // free to spin, no end stops
  m.joints = {j1, j2};
  m.substep = substep;
  m.substeps_per_period = static_cast<int>(std::lround(1e-3 / substep));
  return m;
}

// Over 2 s from rest at (0.3, 0.5) rad: the largest |E - E0 - W|, W the work of the
// constant joint torques, relative to the largest kinetic energy reached.
double worstEnergyError(double substep, double joint_torque, PlantModel::Integrator integrator) {
  const TwoLink arm{.b1 = 0.05, .b2 = 0.02};
  PlantModel m = twoLink(substep, rigidJoint(10.0, 5e-4), rigidJoint(10.0, 2e-4));
  m.integrator = integrator;
  ArmPlant plant(m);
  PlantState s;
  s.q[0] = 0.3;
  s.q[1] = 0.5;
  PlantInput in{};
  in.motor_torque_target[0] = in.motor_torque_target[1] = joint_torque / 10.0;
  const double e0 = arm.energy(s);
  double worst = 0.0, kinetic = 0.0;
  for (int k = 0; k < 2000; ++k) {
    plant.step(in, s);
    const double work = joint_torque * (s.q[0] - 0.3 + s.q[1] - 0.5);
    worst = std::max(worst, std::abs(arm.energy(s) - e0 - work));
    kinetic = std::max(kinetic, arm.energy(s) - arm.potential(s.q[0], s.q[1]));
  }
  return worst / kinetic;
}

// Semi-implicit Euler is first order: the energy error is O(h), of the order of omega h
// relative to the energy in motion (omega up to ~15 rad/s here, so ~1.5e-3 at h = 0.1 ms),
// and halves with the substep. Velocity Verlet is second order: it quarters, from far
// below. A wrong mass matrix or a missing armature term would leave an error that does
// not shrink with h; a half kick on the wrong forces, one that shrinks at first order.
void expectEnergyOrder(double joint_torque, PlantModel::Integrator integrator, double ratio,
                       double below) {
  const double coarse = worstEnergyError(1e-4, joint_torque, integrator),
               fine = worstEnergyError(5e-5, joint_torque, integrator);
  EXPECT_LT(coarse, below);
  EXPECT_NEAR(coarse / fine, ratio, 0.1 * ratio)
      << coarse << " at 0.1 ms, " << fine << " at 0.05 ms";
}

TEST(RigidJoints, FrictionlessTwoLinkArmConservesEnergyToTheOrderOfItsScheme) {
  expectEnergyOrder(0.0, PlantModel::Integrator::kSemiImplicitEuler, 2.0, 1.5e-3);
  expectEnergyOrder(0.0, PlantModel::Integrator::kVerlet, 4.0, 1e-6);
}

TEST(RigidJoints, WorkOfAConstantDriveTorqueEqualsTheEnergyGained) {
  expectEnergyOrder(0.5, PlantModel::Integrator::kSemiImplicitEuler, 2.0, 1.5e-3);
  expectEnergyOrder(0.5, PlantModel::Integrator::kVerlet, 4.0, 1e-6);
}

TEST(RigidJoints, VerletOnAnArmMixingRigidAndElasticJointsIsRefusedNamingTheKey) {
  JointDriveTrain elastic;
  elastic.stiffness = 2000.0;
  elastic.brake = false;
  PlantModel m = twoLink(1e-4, rigidJoint(10.0, 5e-4), elastic);
  try {
    ArmPlant plant(m);
    ADD_FAILURE() << "a mixed arm stepped by verlet";
  } catch (const PlantModelError& e) {
    EXPECT_EQ(e.key(), "timing.integrator");
    EXPECT_NE(std::string(e.what()).find("use euler"), std::string::npos) << e.what();
  }
  m.integrator = PlantModel::Integrator::kSemiImplicitEuler;
  EXPECT_NO_THROW(ArmPlant{m});
}

// Joint 1 rigid, joint 2 elastic: the energy counts the elastic rotor and the spring;
// relative to the energy in motion (kinetic and spring), as above. With Coulomb friction
// on joint 1 (sliding one way under a drive torque, no gravity) the rigid solver's
// friction path sets the elastic joint's acceleration through the friction impulse:
// W = (tau - tau_c) (q1 - q1(0)) while q1' >= 0.
double worstMixedEnergyError(double substep, double coulomb = 0.0) {
  const TwoLink arm{.b1 = 0.05};
  JointDriveTrain elastic;
  elastic.gear_ratio = 10.0;
  elastic.rotor_inertia = 2e-4;  // B = 0.02
  elastic.stiffness = 2000.0;
  elastic.spring_damping = 0.0;
  elastic.brake = false;
  JointDriveTrain rigid = rigidJoint(10.0, 5e-4);
  rigid.coulomb_friction = coulomb;
  PlantModel m = twoLink(substep, rigid, elastic);
  m.integrator = PlantModel::Integrator::kSemiImplicitEuler;  // verlet refuses a mixed arm
  const double drive = coulomb > 0.0 ? 1.0 : 0.0;             // N m at joint 1
  if (coulomb > 0.0) m.gravity.setZero();
  const double g_scale = coulomb > 0.0 ? 0.0 : 1.0;
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({0.3, 0.5}, 0.0);
  s.motor_torque = {};
  auto energy = [&](const PlantState& x) {
    return arm.energy(x) - (1.0 - g_scale) * arm.potential(x.q[0], x.q[1]) +
           0.5 * 0.02 * x.phid[1] * x.phid[1] + 0.5 * 2000.0 * std::pow(x.phi[1] - x.q[1], 2);
  };
  const double e0 = energy(s), q1_0 = s.q[0];
  double worst = 0.0, moving = 0.0, slowest = 0.0;
  PlantInput in{};
  in.motor_torque_target[0] = drive / 10.0;
  for (int k = 0; k < 2000; ++k) {
    plant.step(in, s);
    const double work = (drive - coulomb) * (s.q[0] - q1_0);
    worst = std::max(worst, std::abs(energy(s) - e0 - work));
    moving = std::max(moving, energy(s) - g_scale * arm.potential(s.q[0], s.q[1]));
    slowest = std::min(slowest, s.qd[0]);
  }
  if (coulomb > 0.0) {
    EXPECT_GE(slowest, 0.0) << "joint 1 turned back: the friction work is not (tau - tau_c) dq";
  }
  return worst / moving;
}

TEST(RigidJoints, AChainMixingRigidAndElasticJointsConservesEnergyToFirstOrder) {
  const double coarse = worstMixedEnergyError(1e-4), fine = worstMixedEnergyError(5e-5);
  EXPECT_LT(coarse, 1.5e-3);
  EXPECT_NEAR(coarse / fine, 2.0, 0.1) << coarse << " at 0.1 ms, " << fine << " at 0.05 ms";
}

TEST(RigidJoints, AnElasticJointBesideASlidingRigidOneBalancesEnergyToFirstOrder) {
  const double coarse = worstMixedEnergyError(1e-4, 0.3), fine = worstMixedEnergyError(5e-5, 0.3);
  EXPECT_LT(coarse, 1.5e-3);
  EXPECT_NEAR(coarse / fine, 2.0, 0.1) << coarse << " at 0.1 ms, " << fine << " at 0.05 ms";
}

TEST(RigidJoints, CoulombFrictionSticksExactlyBelowItsLevelAndSlipsAbove) {
  PlantModel m = rigidPendulum(10.0, 1e-3);  // B = 0.1
  m.gravity.setZero();
  m.joints[0].coulomb_friction = 2.0;
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.motor_torque_target[0] = 0.1999;  // 1.999 N m at the joint
  for (int k = 0; k < 1000; ++k) plant.step(in, s);
  EXPECT_EQ(s.q[0], 0.0);
  EXPECT_EQ(s.qd[0], 0.0);
  EXPECT_EQ(s.qdd[0], 0.0);
  in.motor_torque_target[0] = 0.5;  // 5 N m
  for (int k = 0; k < 1000; ++k) plant.step(in, s);
  const double alpha = (5.0 - 2.0) / (kIpivot + 0.1);
  EXPECT_NEAR(s.qdd[0], alpha, 1e-9 * alpha);
  EXPECT_NEAR(s.qd[0], alpha * 1.0, 1e-9);
}

TEST(RigidJoints, ViscousFrictionGivesTheTerminalSpeedAtAnySubstep) {
  PlantModel m = rigidPendulum(10.0, 1e-3);
  m.gravity.setZero();
  m.joints[0].coulomb_friction = 2.0;
  m.joints[0].viscous_friction = 0.5;
  m.substep = 1e-3;  // implicit: stable for any h
  m.substeps_per_period = 1;
  m.robot.joints[0].lower = -1e6;  // it turns 120 rad: no end stops
  m.robot.joints[0].upper = 1e6;
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.motor_torque_target[0] = 0.5;
  for (int k = 0; k < 20000; ++k) plant.step(in, s);  // 28 time constants
  EXPECT_NEAR(s.qd[0], (5.0 - 2.0) / 0.5, 1e-9);
}

TEST(RigidJoints, TheBrakeHoldsAgainstGravityAndStopsAMovingJoint) {
  ArmPlant plant(rigidPendulum(10.0, 1e-3));
  PlantState s;
  s.q[0] = M_PI / 2;  // horizontal: the largest gravity torque
  PlantInput in{};
  in.brake[0] = true;
  for (int k = 0; k < 1000; ++k) plant.step(in, s);
  EXPECT_EQ(s.q[0], M_PI / 2);
  EXPECT_EQ(s.qd[0], 0.0);
  s.qd[0] = 3.0;
  plant.step(in, s);
  EXPECT_EQ(s.qd[0], 0.0);
}

// A shipped rigid arm's config, frictionless (sticking and slipping are discontinuities
// no scheme steps at its order), open loop for 2 s at `substeps` per period: pushed off
// home at 0.3 rad/s per joint under home's holding torques, a motion through changing
// gravity and inertia that stays clear of the end stops. Every joint's angle at the end.
JointArray swungOpenLoop(const std::string& config, int substeps,
                         PlantModel::Integrator integrator) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/" + config);
  PlantModel m = cfg.plant;
  for (auto& j : m.joints) j.coulomb_friction = j.viscous_friction = j.errors.static_friction = 0.0;
  m.integrator = integrator;
  m.substeps_per_period = substeps;
  m.substep = static_cast<double>(m.period_ns) * 1e-9 / substeps;
  ArmPlant plant(m);
  PlantState s = plant.equilibrium(cfg.plant.home, 0.0);
  PlantInput in{};
  for (size_t k = 0; k < m.joints.size(); ++k) {
    in.motor_torque_target[k] = s.motor_torque[k];  // home's holding torques, held
    s.qd[k] = s.phid[k] = 0.1;                      // and pushed off
  }
  const auto periods = static_cast<int>(1e9 / static_cast<double>(m.period_ns));
  for (int k = 0; k < periods; ++k) plant.step(in, s);
  return s.q;
}

// The largest joint angle error after 2 s at the shipped substeps and at twice as many,
// against 16 times as many: their ratio.
double convergenceRatio(const std::string& config, PlantModel::Integrator integrator,
                        double* shipped_error) {
  const int n = loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/" + config)
                    .plant.substeps_per_period;
  const JointArray ref = swungOpenLoop(config, 16 * n, integrator);
  const JointArray a = swungOpenLoop(config, n, integrator),
                   b = swungOpenLoop(config, 2 * n, integrator);
  double ea = 0.0, eb = 0.0;
  for (size_t k = 0; k < kMaxJoints; ++k) {
    ea = std::max(ea, std::abs(a[k] - ref[k]));
    eb = std::max(eb, std::abs(b[k] - ref[k]));
  }
  *shipped_error = ea;
  return ea / eb;
}

// The oracle's check (against MuJoCo on the same URDF the schemes agree to 1e-14 rad):
// Verlet converges at second order on both shipped rigid arms, Euler at first.
TEST(RigidJoints, TheShippedRigidArmsConvergeAtTheOrderOfTheirScheme) {
  for (const std::string config : {"rv2aj.yaml", "planar_2link.yaml"}) {
    double verlet_error = 0.0, euler_error = 0.0;
    const double verlet = convergenceRatio(config, PlantModel::Integrator::kVerlet, &verlet_error);
    const double euler =
        convergenceRatio(config, PlantModel::Integrator::kSemiImplicitEuler, &euler_error);
    std::fprintf(stderr, "%s: verlet %.3g rad (ratio %.2f), euler %.3g rad (ratio %.2f)\n",
                 config.c_str(), verlet_error, verlet, euler_error, euler);
    // Against a reference at h/16: 4 (1 - 16^-2) / (1 - 8^-2) = 4.05 for order 2,
    // 2 (1 - 16^-1) / (1 - 8^-1) = 2.14 for order 1.
    EXPECT_NEAR(verlet, 4.05, 0.6) << config;
    EXPECT_NEAR(euler, 2.14, 0.3) << config;
    EXPECT_LT(verlet_error, 0.05 * euler_error) << config;
  }
}

PlantModel rigidDobDpf(JointArray& home) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  for (auto& j : cfg.plant.joints) j.kind = JointDriveTrain::Kind::kRigid;
  home = cfg.plant.home;
  return cfg.plant;
}

TEST(RigidJoints, AChainWhoseNetTorquesStayBelowItsFrictionDoesNotMoveAtAll) {
  JointArray home;
  const PlantModel m = rigidDobDpf(home);
  ArmPlant plant(m);
  const PlantState start = plant.equilibrium(home, 2.2);
  PlantState s = start;
  PlantInput in{};
  for (size_t k = 0; k < m.joints.size(); ++k) {
    // Half the friction level off balance, alternately up and down: every joint sticks,
    // the coupling through M included.
    const double off = 0.5 * m.joints[k].coulomb_friction / m.joints[k].gear_ratio;
    in.motor_torque_target[k] = start.motor_torque[k] + (k % 2 ? off : -off);
  }
  for (int k = 0; k < 1000; ++k) plant.step(in, s);
  for (size_t k = 0; k < m.joints.size(); ++k) {
    EXPECT_EQ(s.q[k], start.q[k]) << "joint " << k + 1;
    EXPECT_EQ(s.qd[k], 0.0) << "joint " << k + 1;
  }
}

TEST(RigidJoints, ABrakedJointHoldsExactlyWhileTheChainAroundItMoves) {
  JointArray home;
  PlantModel m = rigidDobDpf(home);
  for (auto& j : m.joints) j.coulomb_friction = j.viscous_friction = 0.0;
  ArmPlant plant(m);
  const PlantState start = plant.equilibrium(home, 0.0);
  PlantState s = start;
  PlantInput in{};  // no motor torque: the arm falls, but for joint 2
  in.brake[1] = true;
  for (int k = 0; k < 300; ++k) plant.step(in, s);
  EXPECT_EQ(s.q[1], start.q[1]);
  EXPECT_EQ(s.qd[1], 0.0);
  EXPECT_GT(std::abs(s.q[2] - start.q[2]), 0.01);  // the elbow fell
}

TEST(RigidJoints, ARigidArmAtEquilibriumHoldsAgainstGravity) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  for (auto& j : cfg.plant.joints) {
    j.kind = JointDriveTrain::Kind::kRigid;
    j.coulomb_friction = 0.0;  // nothing but the motors holds it
    j.errors = {};             // no cogging detents either
  }
  ArmPlant plant(cfg.plant);
  const PlantState start = plant.equilibrium(cfg.plant.home, 2.2);
  PlantState s = start;
  PlantInput in{};
  in.motor_torque_target = start.motor_torque;
  for (int k = 0; k < 1000; ++k) plant.step(in, s);
  for (int i = 0; i < plant.dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    EXPECT_NEAR(s.q[k], start.q[k], 1e-9) << "joint " << i + 1;
    EXPECT_EQ(s.phi[k], s.q[k]) << "joint " << i + 1;
    EXPECT_EQ(start.phi[k], start.q[k]) << "joint " << i + 1;
  }
}

}  // namespace
}  // namespace hil::emu
