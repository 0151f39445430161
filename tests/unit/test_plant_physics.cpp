// The plant against analytic results: pendulum period and energy, static deflection
// tau/k under gravity and under a force at the flange or at a link point, equilibrium at rest,
// Coulomb sticking.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/plant/motor_side.h"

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
  const Eigen::Vector3d at = plant.pointOnLink(0, Eigen::Vector3d(0.0, 0.0, -0.3));
  const Eigen::Vector3d arm = at - Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_NEAR(arm.norm(), 0.3, 1e-9);
  EXPECT_NEAR(std::atan2(-arm.x(), -arm.z()), s.q[0], 1e-9);
}

TEST(PlantPhysics, ArmAtEquilibriumStaysAtRest) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  ArmPlant plant(cfg.plant);
  for (double payload : {0.0, 2.2}) {
    PlantState s = plant.equilibrium(cfg.home, payload);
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

}  // namespace
}  // namespace hil::emu
