// The plant against analytic results: pendulum period and energy, static deflection
// tau/k under gravity and under a force at the flange or at a link point, equilibrium at rest,
// Coulomb sticking; the stability guard, the clock, the end stops, full inertia tensors and
// the motion of a point on a link.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/plant/motor_side.h"
#include "hil/emu/plant/plant_model_error.h"
#include "hil/util/config_error.h"
#include "scratch.h"

namespace hil::emu {
namespace {

constexpr double kG = 9.81, kM = 1.0, kL = 0.5, kIcom = 0.001;

PlantModel pendulum(double stiffness, double rotor_inertia, double damping) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  JointDriveTrain j;
  j.gear_ratio = 1.0;
  j.rotor_inertia = rotor_inertia;
  j.stiffness = stiffness;
  j.spring_damping = damping;
  j.brake = false;
  m.joints = {j};
  m.substep = 1e-4;
  m.substeps_per_period = 10;
  return m;
}

TEST(PlantPhysics, PendulumPeriodMatchesTheAnalyticValue) {
  const double B = 0.01, k = 1e4, theta0 = 0.05;
  ArmPlant plant(pendulum(k, B, 0.0));
  PlantState s = plant.equilibrium({theta0}, 0.0);
  const PlantInput in{};                            // no torque, no brake
  const double inertia = kM * kL * kL + kIcom + B;  // link and rotor swing together
  const double t0 = 2 * M_PI * std::sqrt(inertia / (kM * kG * kL));
  const double expected = t0 * (1 + theta0 * theta0 / 16.0);  // finite-amplitude correction
  std::vector<double> crossings;
  double prev = s.q[0];
  for (int k_step = 0; k_step < 12000; ++k_step) {
    plant.step(in, s);
    if (prev < 0.0 && s.q[0] >= 0.0) {
      // Linear interpolation of the zero crossing inside the period.
      const double frac = -prev / (s.q[0] - prev);
      crossings.push_back((k_step + frac) * 1e-3);
    }
    prev = s.q[0];
  }
  ASSERT_GE(crossings.size(), 6u);
  const double measured =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured / expected, 1.0, 2e-3)
      << "measured " << measured << " s, analytic " << expected;
}

TEST(PlantPhysics, EnergyIsConservedWithoutDampingOrFriction) {
  const double B = 0.01, k = 1e4;
  ArmPlant plant(pendulum(k, B, 0.0));
  PlantState s = plant.equilibrium({1.0}, 0.0);  // a large swing: 57 degrees
  auto energy = [&](const PlantState& x) {
    const double J = kM * kL * kL + kIcom;
    return 0.5 * J * x.qd[0] * x.qd[0] + 0.5 * B * x.phid[0] * x.phid[0] +
           0.5 * k * std::pow(x.phi[0] - x.q[0], 2) - kM * kG * kL * std::cos(x.q[0]);
  };
  const double e0 = energy(s);
  const double swing = kM * kG * kL * (1 - std::cos(1.0));
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    plant.step(PlantInput{}, s);
    worst = std::max(worst, std::abs(energy(s) - e0));
  }
  EXPECT_LT(worst / swing, 5e-3) << "energy drift " << worst << " J of " << swing << " J";
}

TEST(PlantPhysics, StaticDeflectionUnderGravityIsTorqueOverStiffness) {
  const double k = 2e4;
  ArmPlant plant(pendulum(k, 0.01, 20.0));
  // Motor held by its brake at 90 deg (link horizontal), spring unloaded at the start.
  PlantState s;
  s.q[0] = s.phi[0] = M_PI / 2;
  PlantInput in{};
  in.brake[0] = true;
  for (int i = 0; i < 5000; ++i) plant.step(in, s);
  const double deflection = s.phi[0] - s.q[0];
  const double tau = kM * kG * kL * std::sin(s.q[0]);  // gravity torque at the deflected angle
  EXPECT_NEAR(deflection, tau / k, 1e-6 * tau / k + 1e-12);
  EXPECT_NEAR(std::abs(s.qd[0]), 0.0, 1e-9);
}

TEST(PlantPhysics, StaticDeflectionUnderAFlangeForceIsTorqueOverStiffness) {
  const double k = 5e3;
  PlantModel m = pendulum(k, 0.01, 10.0);
  m.gravity.setZero();
  ArmPlant plant(m);
  PlantState s;  // hanging straight down, unloaded
  PlantInput in{};
  in.brake[0] = true;
  in.flange_force = {20.0, 0.0, 0.0};  // 20 N horizontal at the flange
  for (int i = 0; i < 5000; ++i) plant.step(in, s);
  // The flange is 1.0 m from the axis, twice the COM's distance: the force's moment
  // about the COM must be applied too.
  const double lever = 1.0 * std::cos(s.q[0]);
  EXPECT_NEAR(s.phi[0] - s.q[0], 20.0 * lever / k, 1e-6);
}

TEST(PlantPhysics, StaticDeflectionUnderAForceAtALinkPointIsTorqueOverStiffness) {
  const double k = 5e3;
  PlantModel m = pendulum(k, 0.01, 10.0);
  m.gravity.setZero();
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.brake[0] = true;
  in.flange_force = {20.0, 0.0, 0.0};
  in.force_link = 0;
  in.force_point = {0.0, 0.0, -0.3};  // 0.3 m down the pendulum (its URDF frame)
  for (int i = 0; i < 5000; ++i) plant.step(in, s);
  EXPECT_NEAR(s.phi[0] - s.q[0], 20.0 * 0.3 * std::cos(s.q[0]) / k, 1e-6);
  // The point swung with the link: 0.3 m from the axis (1 m up), at the link's angle.
  const Eigen::Vector3d at = plant.pointOnLink(s, 0, Eigen::Vector3d(0.0, 0.0, -0.3));
  const Eigen::Vector3d arm = at - Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_NEAR(arm.norm(), 0.3, 1e-9);
  EXPECT_NEAR(std::atan2(-arm.x(), -arm.z()), s.q[0], 1e-9);
}

TEST(PlantPhysics, ArmAtEquilibriumStaysAtRest) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  ArmPlant plant(cfg.plant);
  for (double payload : {0.0, 2.2}) {
    PlantState s = plant.equilibrium(cfg.plant.home, payload);
    const PlantState start = s;
    PlantInput in{};
    for (int i = 0; i < 5; ++i) in.brake[static_cast<size_t>(i)] = true;
    for (int i = 0; i < 1000; ++i) plant.step(in, s);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(s.q[static_cast<size_t>(i)], start.q[static_cast<size_t>(i)], 1e-9)
          << "joint " << i + 1;
    }
  }
}

// What a joint-torque sensor would read at rest: the torque that holds the arm, on the
// elastic DOB-DPF arm (its springs) and the rigid RV-2AJ (motor through the gear, less
// nothing: no motion), and with the holding motor torques applied on the rigid arm.
TEST(JointTorque, AtRestEveryJointTransmitsTheGravityTorque) {
  for (const char* arm : {"dobdpf", "rv2aj"}) {
    EmulatorConfig cfg =
        loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/" + arm + ".yaml");
    ArmPlant plant(cfg.plant);
    PlantState s = plant.equilibrium(cfg.plant.home, 2.2);
    const JointArray hold = plant.gravityTorque(s);
    EXPECT_EQ(s.joint_torque, hold) << arm;
    PlantInput in{};
    in.motor_torque_target = s.motor_torque;
    for (int i = 0; i < plant.dof(); ++i)
      in.brake[static_cast<size_t>(i)] =
          cfg.plant.joints[static_cast<size_t>(i)].kind == JointDriveTrain::Kind::kElastic;
    for (int k = 0; k < 100; ++k) plant.step(in, s);
    for (size_t i = 0; i < static_cast<size_t>(plant.dof()); ++i) {
      EXPECT_NEAR(s.joint_torque[i], hold[i], 1e-6 * (1.0 + std::abs(hold[i])))
          << arm << " joint " << i + 1;
    }
  }
}

TEST(MotorSide, CoulombFrictionSticksBelowItsLevelAndSlipsAbove) {
  JointDriveTrain j;
  j.gear_ratio = 10;
  j.rotor_inertia = 1e-3;  // B = 0.1
  j.coulomb_friction = 2.0;
  // 0.15 N m at the motor = 1.5 N m at the joint: below 2 N m, it stays.
  MotorSideResult r = stepMotorSide(j, 0.0, 0.0, 0.15, 0.0, false, 1e-4);
  EXPECT_EQ(r.phid, 0.0);
  // 0.5 N m = 5 N m at the joint: accelerates at (5 - 2) / 0.1 = 30 rad/s^2.
  double phid = 0.0, phi = 0.0;
  for (int i = 0; i < 1000; ++i) {
    r = stepMotorSide(j, phi, phid, 0.5, 0.0, false, 1e-4);
    phi = r.phi;
    phid = r.phid;
  }
  EXPECT_NEAR(phid, 30.0 * 0.1, 1e-9);
  // A brake holds whatever the torque.
  EXPECT_EQ(stepMotorSide(j, 1.0, 3.0, 100.0, 0.0, true, 1e-4).phid, 0.0);
}

// ---- The stability guard and the clock ---------------------------------------------

PlantModel dobdpfWithOneSubstep(double substep) {
  const EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  PlantModel m = cfg.plant;
  m.substep = substep;
  m.substeps_per_period = 1;
  m.period_ns = std::llround(substep * 1e9);
  return m;
}

// The refusal's message, with the config key it names as data after a '|'.
std::string refusal(const PlantModel& m) {
  try {
    ArmPlant plant(m);
  } catch (const PlantModelError& e) {
    return std::string(e.what()) + "|" + e.configKey();
  }
  return "";
}

TEST(StabilityGuard, AWristJointTooStiffForItsSubstepIsRefusedThoughItsRotorAloneLooksSlow) {
  PlantModel m = dobdpfWithOneSubstep(3.9e-3);
  // Only joint 4 elastic. On its rotor alone, sqrt(k/B) h = 0.44: the loader accepts it;
  // the coupled mode with the light wrist link is 0.57 / ms, omega h = 2.2: it diverges.
  for (int i : {0, 1, 2, 4}) m.joints[static_cast<size_t>(i)].kind = JointDriveTrain::Kind::kRigid;
  m.integrator = PlantModel::Integrator::kSemiImplicitEuler;  // a mixed arm's only scheme
  const JointDriveTrain& j4 = m.joints[3];
  EXPECT_LT(std::sqrt(j4.stiffness / j4.reflectedInertia()) * 3.9e-3, 0.5);
  const std::string what = refusal(m);
  EXPECT_EQ(what.rfind("joint 4: ", 0), 0u) << what;
  EXPECT_NE(what.find("stiffness 640 N m/rad"), std::string::npos) << what;
  EXPECT_NE(what.find("substep of 0.0039 s"), std::string::npos) << what;
  EXPECT_EQ(what.substr(what.find('|')), "|joints[3].stiffness_nm_per_rad");
}

TEST(StabilityGuard, TheElasticArmIsRefusedAtOneLongSubstepAndAcceptedAtShortOnes) {
  EXPECT_EQ(refusal(dobdpfWithOneSubstep(3.9e-3)).rfind("joint ", 0), 0u);
  // Its link-side friction's band (0.01 rad/s) is stable up to about 0.13 ms (joint 3).
  EXPECT_NE(refusal(dobdpfWithOneSubstep(5e-4)).find("].output_friction_band_rad_s"),
            std::string::npos);
  EXPECT_EQ(refusal(dobdpfWithOneSubstep(1.25e-4)), "");
  EXPECT_EQ(refusal(dobdpfWithOneSubstep(1e-4)), "");
}

TEST(StabilityGuard, AModelJustInsideTheLimitIsAcceptedAndStaysBounded) {
  const double B = 0.01, J = kM * kL * kL + kIcom, h = 1e-4;
  const double k_limit = std::pow(0.5 / h, 2) / (1.0 / B + 1.0 / J);  // omega h = 0.5
  EXPECT_NE(refusal(pendulum(1.02 * k_limit, B, 0.0)), "");
  ArmPlant plant(pendulum(0.98 * k_limit, B, 0.0));
  PlantState s = plant.equilibrium({0.3}, 0.0);
  s.phi[0] += 1e-3;  // sets the rotor-link mode ringing, undamped
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    plant.step(PlantInput{}, s);
    worst = std::max(worst, std::abs(s.phi[0] - s.q[0]));
  }
  // The ring's amplitude (the static deflection is 6e-6 rad) neither grows nor blows up.
  EXPECT_LT(worst, 1.2e-3);
  EXPECT_LT(std::abs(s.q[0]), 0.31);
}

TEST(PlantClock, AdvancesByExactlyOneControlPeriodPerStepWithThreeSubsteps) {
  PlantModel m = pendulum(1e4, 0.01, 0.0);
  m.substep = 1e-3 / 3;
  m.substeps_per_period = 3;
  m.period_ns = 1'000'000;
  ArmPlant plant(m);
  PlantState s;
  for (int64_t k = 1; k <= 1000; ++k) {
    plant.step(PlantInput{}, s);
    ASSERT_EQ(s.time_ns, k * 1'000'000);
  }
  EXPECT_EQ(s.time_ns, 1'000'000'000);
}

TEST(PlantClock, APeriodThatIsNotItsSubstepsIsRefused) {
  PlantModel m = pendulum(1e4, 0.01, 0.0);
  m.period_ns = 2'000'000;  // 10 substeps of 0.1 ms are 1 ms
  EXPECT_NE(refusal(m).find("period_ns"), std::string::npos);
  EXPECT_NE(refusal(m).find("|timing"), std::string::npos);
}

// ---- End stops ---------------------------------------------------------------------

PlantModel limitedPendulum(JointDriveTrain::Kind kind) {
  PlantModel m = pendulum(1e4, 0.01, 20.0);
  m.joints[0].kind = kind;
  m.gravity.setZero();
  m.robot.joints[0].lower = -0.5;
  m.robot.joints[0].upper = 0.5;
  return m;
}

TEST(EndStops, TheStaticPenetrationOfARigidJointIsTorqueOverTheDerivedStiffness) {
  ArmPlant plant(limitedPendulum(JointDriveTrain::Kind::kRigid));
  const double j_eff = kM * kL * kL + kIcom + 0.01, h = 1e-4;  // link and rotor
  const double k_stop = plant.endStopStiffness(0);
  EXPECT_NEAR(k_stop, j_eff * std::pow(0.2 / h, 2), 1e-9 * k_stop);
  EXPECT_NEAR(plant.endStopDamping(0), 2.0 * std::sqrt(k_stop * j_eff), 1e-9 * k_stop);
  PlantState s;
  s.q[0] = 0.4;
  PlantInput in{};
  in.motor_torque_target[0] = 2.0;  // N = 1: 2 N m into the upper stop
  for (int k = 0; k < 2000; ++k) plant.step(in, s);
  EXPECT_NEAR(s.q[0] - 0.5, 2.0 / k_stop, 1e-6 * 2.0 / k_stop);
  EXPECT_NEAR(s.qd[0], 0.0, 1e-9);
}

TEST(EndStops, TheStaticPenetrationOfAnElasticJointIsTorqueOverTheGivenStiffness) {
  PlantModel m = limitedPendulum(JointDriveTrain::Kind::kElastic);
  m.joints[0].end_stop_stiffness = 5e4;
  ArmPlant plant(m);
  EXPECT_EQ(plant.endStopStiffness(0), 5e4);
  EXPECT_NEAR(plant.endStopDamping(0), 2.0 * std::sqrt(5e4 * (kM * kL * kL + kIcom)), 1e-9);
  PlantState s;
  PlantInput in{};
  in.motor_torque_target[0] = -2.0;  // into the lower stop
  for (int k = 0; k < 5000; ++k) plant.step(in, s);
  EXPECT_NEAR(s.q[0] + 0.5, -2.0 / 5e4, 1e-9);       // the stop carries the torque
  EXPECT_NEAR(s.phi[0] - s.q[0], -2.0 / 1e4, 1e-9);  // and so does the spring
}

TEST(EndStops, AStopPushesTheLinkOutButNeverPullsItIn) {
  ArmPlant plant(limitedPendulum(JointDriveTrain::Kind::kRigid));
  PlantState s;
  s.q[0] = 0.45;
  s.qd[0] = 1.0;  // coasting into the upper stop
  bool touched = false;
  for (int k = 0; k < 300; ++k) {
    plant.step(PlantInput{}, s);
    if (s.q[0] > 0.5) {
      touched = true;
      EXPECT_LE(s.qdd[0], 0.0) << "period " << k;
    }
  }
  EXPECT_TRUE(touched);
  // A critically damped spring that could pull would only creep back to the limit; this
  // one lets go, and the link leaves with part of its speed.
  EXPECT_LT(s.q[0], 0.5);
  EXPECT_LT(s.qd[0], -0.1);
}

TEST(EndStops, AJointInsideItsLimitsFeelsNothingOfThemBitForBit) {
  PlantModel soft = pendulum(1e4, 0.01, 0.0), stiff = soft, wide = soft;
  for (PlantModel* m : {&soft, &stiff}) {
    m->robot.joints[0].lower = -0.5;
    m->robot.joints[0].upper = 0.5;
  }
  soft.joints[0].end_stop_stiffness = 1e3;
  soft.joints[0].end_stop_damping = 1.0;
  ArmPlant a(soft), b(stiff), c(wide);
  PlantState sa = a.equilibrium({0.3}, 0.0), sb = sa, sc = sa;  // swings within +-0.3 rad
  for (int k = 0; k < 3000; ++k) {
    a.step(PlantInput{}, sa);
    b.step(PlantInput{}, sb);
    c.step(PlantInput{}, sc);
  }
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(sa, sc);
}

// ---- Full inertia tensors ----------------------------------------------------------

// pendulum_full_inertia.urdf: about its axis, iyy + m (x^2 + z^2) of the COM offset.
constexpr double kFullMass = 1.5, kFullAxisInertia = 0.03 + 1.5 * (0.1 * 0.1 + 0.4 * 0.4);
const Eigen::Vector3d kFullCom(0.1, 0.05, -0.4), kPivot(0.0, 0.0, 1.0);

PlantModel fullInertiaPendulum() {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum_full_inertia.urdf");
  JointDriveTrain j;
  j.kind = JointDriveTrain::Kind::kRigid;
  j.gear_ratio = 1.0;
  j.rotor_inertia = 0.01;
  j.brake = false;
  m.joints = {j};
  return m;
}

TEST(FullInertia, APendulumTurnsWithTheTensorAboutItsAxisPlusTheOffsetTerm) {
  PlantModel m = fullInertiaPendulum();
  EXPECT_EQ(m.robot.links[0].inertia(0, 1), 0.003);  // the loader kept the full tensor
  EXPECT_EQ(m.robot.links[0].inertia(2, 0), -0.004);
  m.gravity.setZero();
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.motor_torque_target[0] = 1.0;
  const double alpha = 1.0 / (kFullAxisInertia + 0.01);
  // a^T I a + m d^2 holds at any speed: the products of inertia load the bearing only.
  for (int k = 0; k < 1000; ++k) {
    plant.step(in, s);
    ASSERT_NEAR(s.qdd[0], alpha, 1e-9 * alpha) << "period " << k;
  }
}

TEST(FullInertia, ItsSmallOscillationPeriodUsesTheAxialInertia) {
  ArmPlant plant(fullInertiaPendulum());
  // The COM (0.1, -0.4) in the swing plane hangs straight down at tan(theta0) = 0.25.
  const double theta0 = std::atan(0.25), d = std::sqrt(0.17);
  PlantState s = plant.equilibrium({theta0 + 0.02}, 0.0);
  s.motor_torque[0] = 0.0;
  const double expected = 2 * M_PI * std::sqrt((kFullAxisInertia + 0.01) / (kFullMass * kG * d)) *
                          (1 + 0.02 * 0.02 / 16.0);
  std::vector<double> crossings;
  double prev = s.q[0] - theta0;
  for (int k = 0; k < 8000; ++k) {
    plant.step(PlantInput{}, s);
    const double x = s.q[0] - theta0;
    if (prev < 0.0 && x >= 0.0) crossings.push_back((k - prev / (x - prev)) * 1e-3);
    prev = x;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured / expected, 1.0, 2e-3) << "measured " << measured << " s";
}

TEST(FullInertia, GravityTorqueFlangeAndLinkPointsStayInTheUrdfFrame) {
  ArmPlant plant(fullInertiaPendulum());
  for (double q : {-1.0, 0.3, 2.0}) {
    PlantState s;
    s.q[0] = q;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(q, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d weight(0.0, 0.0, -kFullMass * kG);
    const double hold = -Eigen::Vector3d::UnitY().dot((r * kFullCom).cross(weight));
    EXPECT_NEAR(plant.gravityTorque(s)[0], hold, 1e-12) << "q " << q;
    const FlangeTruth f = plant.flange(s);
    EXPECT_LT((f.position - (kPivot + r * Eigen::Vector3d(0, 0, -0.8))).norm(), 1e-12);
    EXPECT_LT(f.orientation.angularDistance(Eigen::Quaterniond(r)), 1e-12);
    const Eigen::Vector3d x(0.2, -0.1, -0.3);
    EXPECT_LT((plant.pointOnLink(s, 0, x) - (kPivot + r * x)).norm(), 1e-12);
  }
}

TEST(FullInertia, AForceAtALinkPointActsThereInTheUrdfFrame) {
  PlantModel m = fullInertiaPendulum();
  m.joints[0].kind = JointDriveTrain::Kind::kElastic;
  m.joints[0].stiffness = 5e3;
  m.joints[0].spring_damping = 10.0;
  m.gravity.setZero();
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.brake[0] = true;
  in.flange_force = {20.0, 0.0, 0.0};
  in.force_link = 0;
  in.force_point = {0.1, 0.05, -0.3};
  for (int k = 0; k < 5000; ++k) plant.step(in, s);
  // The point's height below the axis after turning by q is 0.1 sin q + 0.3 cos q.
  const double lever = 0.1 * std::sin(s.q[0]) + 0.3 * std::cos(s.q[0]);
  EXPECT_NEAR(s.phi[0] - s.q[0], 20.0 * lever / 5e3, 1e-9);
}

// pendulum.urdf with its inertia element replaced, in a temp file.
std::string pendulumWithInertia(const std::string& name, const std::string& inertia) {
  std::ifstream in(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string old =
      R"(<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>)";
  std::string urdf = text.str();
  urdf.replace(urdf.find(old), old.size(), inertia);
  const auto path = std::filesystem::path(hil::test::scratchPath("inertia-" + name + ".urdf"));
  std::ofstream(path) << urdf;
  return path.string();
}

void expectInertiaError(const std::string& inertia, const std::string& words) {
  const std::string path = pendulumWithInertia(words.substr(0, 8), inertia);
  try {
    (void)loadRobotDescription(path);
    ADD_FAILURE() << "loaded " << inertia;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "link[arm].inertial.inertia");
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(FullInertia, ATensorNoBodyCanHaveIsRefusedNamingTheFileAndTheElement) {
  // Eigenvalues 0.001 +- 0.002: one negative.
  expectInertiaError(
      R"(<inertia ixx="0.001" ixy="0.002" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>)",
      "not positive semi-definite");
  // Principal moments 0.001, 0.001, 0.003: the largest exceeds the sum of the others.
  expectInertiaError(R"(<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.003"/>)",
                     "triangle inequality");
  // A flat plate (0.001 + 0.002 = 0.003) is a body: accepted.
  const std::string plate = pendulumWithInertia(
      "plate", R"(<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/>)");
  EXPECT_NO_THROW(loadRobotDescription(plate));
  std::filesystem::remove(plate);
}

// two_link_principal.urdf is two_link_rotated.urdf with the link frames turned by Q.
Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

PlantModel spatialTwoLink(const std::string& file) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/" + file);
  JointDriveTrain j;
  j.brake = false;
  m.joints = {j, j};
  return m;
}

TEST(FullInertia, ARotatedDescriptionMovesAsItsPrincipalAxesEquivalent) {
  const PlantModel rotated = spatialTwoLink("two_link_rotated.urdf");
  const Eigen::Matrix3d q1 = rpy(0.2, -0.3, 0.4), q2 = rpy(0.3, -0.5, 0.7);
  const Eigen::Matrix3d i1 = q1 * Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal() * q1.transpose();
  EXPECT_LT((rotated.robot.links[0].inertia - i1).norm(), 1e-15);  // rpy turned into the link
  ArmPlant a(rotated), b(spatialTwoLink("two_link_principal.urdf"));
  PlantState sa = a.equilibrium({0.3, -0.4}, 0.0), sb = b.equilibrium({0.3, -0.4}, 0.0);
  PlantInput in{};
  in.motor_torque_target = {0.01, -0.005};
  for (int k = 0; k < 500; ++k) {
    a.step(in, sa);
    b.step(in, sb);
  }
  ASSERT_GT(std::abs(sa.q[1] + 0.4), 0.05);  // it moved
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(sa.q[i], sb.q[i], 1e-9);
    EXPECT_NEAR(sa.phi[i], sb.phi[i], 1e-9);
  }
  const FlangeTruth fa = a.flange(sa), fb = b.flange(sb);
  EXPECT_LT((fa.position - fb.position).norm(), 1e-9);
  EXPECT_LT(fa.orientation.angularDistance(fb.orientation), 1e-9);
  const Eigen::Vector3d x(0.1, -0.05, 0.02);  // in link 2's frame of two_link_rotated
  EXPECT_LT((a.pointOnLink(sa, 1, x) - b.pointOnLink(sb, 1, q2.transpose() * x)).norm(), 1e-9);
  for (int link : {0, 1}) {
    const Eigen::Matrix3d q = link == 0 ? q1 : q2;
    const ArmPlant::PointMotion ma = a.pointMotion(sa, link, x);
    const ArmPlant::PointMotion mb = b.pointMotion(sb, link, q.transpose() * x);
    EXPECT_LT((ma.position - mb.position).norm(), 1e-9) << "link " << link;
    EXPECT_LT((ma.velocity - mb.velocity).norm(), 1e-8) << "link " << link;
    EXPECT_LT((ma.acceleration - mb.acceleration).norm(), 1e-6) << "link " << link;
    EXPECT_LT((ma.rotation - mb.rotation * q.transpose()).norm(), 1e-9) << "link " << link;
  }
}

// ---- The motion of a point on a link -----------------------------------------------

TEST(PointMotion, APendulumPointAcceleratesByMinusOmegaSquaredRRadiallyAndAlphaRAlong) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  JointDriveTrain j;
  j.kind = JointDriveTrain::Kind::kRigid;
  j.gear_ratio = 1.0;
  j.rotor_inertia = 0.01;
  j.brake = false;
  m.joints = {j};
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({1.0}, 0.0);
  s.motor_torque[0] = 0.0;
  for (int k = 0; k < 300; ++k) plant.step(PlantInput{}, s);  // swinging through
  ASSERT_GT(std::abs(s.qd[0]), 1.0);
  // Verlet's last half kick is on the forces at the step's end: the pendulum's own
  // acceleration at the state it returns.
  EXPECT_NEAR(s.qdd[0], -kM * kG * kL * std::sin(s.q[0]) / (kM * kL * kL + kIcom + 0.01), 1e-12);
  const double r = 0.8;
  const ArmPlant::PointMotion pm = plant.pointMotion(s, 0, Eigen::Vector3d(0.0, 0.0, -r));
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(s.q[0], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d out = rot * Eigen::Vector3d(0, 0, -1);        // from the axis to the point
  const Eigen::Vector3d along = Eigen::Vector3d::UnitY().cross(out);  // for a positive qd
  EXPECT_LT((pm.position - (Eigen::Vector3d(0, 0, 1) + r * out)).norm(), 1e-12);
  EXPECT_LT((pm.velocity - s.qd[0] * r * along).norm(), 1e-12);
  EXPECT_NEAR(pm.acceleration.dot(out), -s.qd[0] * s.qd[0] * r, 1e-12);
  EXPECT_NEAR(pm.acceleration.dot(along), s.qdd[0] * r, 1e-12);
  EXPECT_NEAR(pm.acceleration.y(), 0.0, 1e-12);
  EXPECT_LT((pm.rotation - rot).norm(), 1e-12);
}

TEST(PointMotion, UnderAConstantTorqueFromRestTheFlangeFollowsAlphaT) {
  PlantModel m = pendulum(1e4, 0.01, 0.0);
  m.joints[0].kind = JointDriveTrain::Kind::kRigid;
  m.gravity.setZero();
  ArmPlant plant(m);
  PlantState s;
  PlantInput in{};
  in.motor_torque_target[0] = 0.5;
  const double alpha = 0.5 / (kM * kL * kL + kIcom + 0.01), t = 0.4, r = 1.0;
  for (int k = 0; k < 400; ++k) plant.step(in, s);
  const ArmPlant::PointMotion pm = plant.pointMotion(s, 0, Eigen::Vector3d(0.0, 0.0, -r));
  const Eigen::Vector3d out(-std::sin(s.q[0]), 0.0, -std::cos(s.q[0]));
  const Eigen::Vector3d along(-std::cos(s.q[0]), 0.0, std::sin(s.q[0]));
  EXPECT_NEAR(pm.acceleration.dot(along), alpha * r, 1e-12);
  EXPECT_NEAR(pm.acceleration.dot(out), -std::pow(alpha * t, 2) * r, 1e-12);
  EXPECT_NEAR(pm.velocity.dot(along), alpha * t * r, 1e-12);
}

TEST(PointMotion, OnAMovingParentItCarriesTheParentsMotion) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/two_link.urdf");
  JointDriveTrain j;
  j.gear_ratio = 10.0;
  j.rotor_inertia = 1e-3;
  j.stiffness = 3000.0;
  j.brake = false;
  m.joints = {j, j};
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({0.3, 0.5}, 0.0);
  s.motor_torque = {};
  for (int k = 0; k < 250; ++k) plant.step(PlantInput{}, s);
  ASSERT_GT(std::abs(s.qd[0]) + std::abs(s.qd[1]), 1.0);
  // Planar: a unit vector at angle th is e = (cos, 0, -sin), its derivative n.
  auto e = [](double th) { return Eigen::Vector3d(std::cos(th), 0.0, -std::sin(th)); };
  auto n = [](double th) { return Eigen::Vector3d(-std::sin(th), 0.0, -std::cos(th)); };
  const double l1 = 0.4, l2 = 0.3, a1 = s.q[0], a12 = s.q[0] + s.q[1];
  const double w1 = s.qd[0], w12 = s.qd[0] + s.qd[1], dw1 = s.qdd[0], dw12 = s.qdd[0] + s.qdd[1];
  const ArmPlant::PointMotion pm = plant.pointMotion(s, 1, Eigen::Vector3d(l2, 0.0, 0.0));
  EXPECT_LT((pm.position - (l1 * e(a1) + l2 * e(a12))).norm(), 1e-12);
  EXPECT_LT((pm.velocity - (l1 * w1 * n(a1) + l2 * w12 * n(a12))).norm(), 1e-12);
  const Eigen::Vector3d acc =
      l1 * (dw1 * n(a1) - w1 * w1 * e(a1)) + l2 * (dw12 * n(a12) - w12 * w12 * e(a12));
  EXPECT_LT((pm.acceleration - acc).norm(), 1e-10);
}

}  // namespace
}  // namespace hil::emu
