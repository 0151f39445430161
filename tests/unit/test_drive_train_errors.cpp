// The imperfections of a real drive train, each on its own against its defined effect:
// the reducer's lost motion and transmission error, the output bearing's friction, the
// motor's cogging, the as-built geometry; and the order of convergence of an elastic
// joint's integration against its analytic solution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hil/emu/config/as_built.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/plant/bristle_friction.h"
#include "hil/emu/plant/reducer.h"

namespace hil::emu {
namespace {

constexpr double kLinkInertia = 1.0 * 0.5 * 0.5 + 0.001;  // pendulum.urdf about its axis
constexpr double kArcmin = M_PI / (180.0 * 60.0);

// pendulum.urdf with gravity off: a free link on an elastic joint, gear ratio 1.
PlantModel freeLink(double stiffness, double rotor_inertia, double damping,
                    const DriveTrainErrors& errors = {}) {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  m.gravity = Eigen::Vector3d::Zero();
  JointDriveTrain j;
  j.gear_ratio = 1.0;
  j.rotor_inertia = rotor_inertia;
  j.stiffness = stiffness;
  j.spring_damping = damping;
  j.brake = false;
  j.errors = errors;
  m.joints = {j};
  return m;
}

// The link's rest angle with the motor side held by its brake at phi and `force` (N,
// along +x at the flange 1 m below the axis: a torque of -force about +y).
double restAngle(ArmPlant& plant, double phi, double force) {
  PlantState s;
  s.q[0] = s.phi[0] = phi;
  PlantInput in{};
  in.brake[0] = true;
  in.flange_force = {force, 0.0, 0.0};
  for (int i = 0; i < 4000; ++i) plant.step(in, s);
  EXPECT_LT(std::abs(s.qd[0]), 1e-6);
  return s.q[0];
}

TEST(Backlash, AReversedLoadMovesTheLinkByTheDeadBandPlusTwiceTheSpringsDeflection) {
  const double k = 2000.0, band = 5.0 * kArcmin, force = 4.0;
  DriveTrainErrors e;
  e.backlash = band;
  ArmPlant with(freeLink(k, 0.01, 20.0, e));
  ArmPlant without(freeLink(k, 0.01, 20.0));
  const double travel = restAngle(with, 0.0, force) - restAngle(with, 0.0, -force);
  const double spring_only = restAngle(without, 0.0, force) - restAngle(without, 0.0, -force);
  EXPECT_NEAR(spring_only, -2.0 * force / k, 1e-5 * force / k);  // cos q of the lever
  EXPECT_NEAR(travel, -(2.0 * force / k + band), 1e-3 * band);
}

TEST(Backlash, AfterAReversalOfTheMotorTheLinkMovesOnlyOnceTheDeadBandIsTakenUp) {
  const double band = 5.0 * kArcmin, rate = 0.02;  // motor side driven at 0.02 rad/s
  DriveTrainErrors e;
  e.backlash = band;
  e.output_friction = 0.5;  // holds the link while the teeth are apart
  ArmPlant plant(freeLink(2000.0, 0.01, 20.0, e));
  PlantState s;
  PlantInput in{};
  in.brake[0] = true;  // the motor side moves only where the test puts it
  auto drive = [&](double to) {
    while (std::abs(s.phi[0] - to) > 1e-12) {
      s.phi[0] += std::clamp(to - s.phi[0], -rate * 1e-3, rate * 1e-3);
      plant.step(in, s);
    }
  };
  const double k = 2000.0, push = (e.output_friction + 20.0 * rate) / k;  // friction, damping
  drive(0.01);  // forwards: the leading flank touches and pushes the link
  EXPECT_NEAR(s.phi[0] - s.q[0], band / 2 + push, 0.05 * band);
  // Stopped, the link coasts on until the friction holds it: the spring then carries at
  // most the friction.
  for (int i = 0; i < 300; ++i) plant.step(in, s);
  const double q_forward = s.q[0], rest = s.phi[0] - q_forward;
  EXPECT_GE(rest, band / 2);
  EXPECT_LE(rest, band / 2 + e.output_friction / k + 1e-6);
  drive(0.01 - 0.8 * band);  // back, by less than the band: the link stays
  EXPECT_NEAR(s.q[0], q_forward, 0.02 * band);
  // Back by two bands: the spring unwound, the band crossed, the other flank wound
  // against the friction and the damping; what is left of the travel moves the link.
  drive(0.01 - 2.0 * band);
  EXPECT_NEAR(s.q[0] - s.phi[0], band / 2 + push, 0.05 * band);
  EXPECT_NEAR(q_forward - s.q[0], 2.0 * band - (rest + band / 2 + push), 0.05 * band);
}

TEST(TransmissionError, TheRelaxedLinkSitsAtPhiPlusTheErrorOfTheOutputAndInputRevolutions) {
  DriveTrainErrors e;
  e.transmission[0] = {1.0 * kArcmin, 1.0, 0.3};
  e.transmission[1] = {0.3 * kArcmin, 100.0, 1.1};
  ArmPlant plant(freeLink(2000.0, 0.01, 20.0, e));
  for (const double phi : {0.0, 0.004, 0.011, 0.5, 2.0}) {
    const double expected =
        phi + 1.0 * kArcmin * std::sin(phi + 0.3) + 0.3 * kArcmin * std::sin(100.0 * phi + 1.1);
    EXPECT_NEAR(restAngle(plant, phi, 0.0), expected, 1e-4 * kArcmin) << "phi " << phi;
  }
}

TEST(OutputFriction, ALinkCoastingInTheDeadBandStopsAfterItsMomentumOverTheFriction) {
  DriveTrainErrors e;
  e.backlash = 1.0;  // a band wide enough that the teeth never touch
  e.output_friction = 0.2;
  ArmPlant plant(freeLink(2000.0, 0.01, 0.0, e));
  PlantState s;
  s.qd[0] = 0.05;
  PlantInput in{};
  in.brake[0] = true;
  int steps = 0;
  while (s.qd[0] > 1e-4 && steps < 10000) plant.step(in, s), ++steps;
  const double expected_s = 0.05 * kLinkInertia / 0.2;  // 62.75 ms at constant deceleration
  EXPECT_NEAR(steps * 1e-3, expected_s, 0.03 * expected_s);
  EXPECT_NEAR(s.q[0], 0.5 * 0.05 * expected_s, 0.03 * 0.5 * 0.05 * expected_s);
}

// Where the link comes to rest coasting from qd0 in the dead band, with the output
// friction linear within +-band: constant deceleration F / J down to the band, then an
// exponential decay: J (qd0^2 + band^2) / (2 F).
double coastingDistance(double band, int substeps) {
  DriveTrainErrors e;
  e.backlash = 1.0;
  e.output_friction = 0.2;
  e.output_friction_band = band;
  PlantModel m = freeLink(2000.0, 0.01, 0.0, e);
  m.substeps_per_period = substeps;
  m.substep = 1e-3 / substeps;
  ArmPlant plant(m);
  PlantState s;
  s.qd[0] = 0.02;
  PlantInput in{};
  in.brake[0] = true;
  for (int i = 0; i < 2000; ++i) plant.step(in, s);
  EXPECT_LT(std::abs(s.qd[0]), 1e-9);
  return s.q[0];
}

TEST(OutputFriction, AConfiguredBandIsTheSameFrictionLawAtEverySubstep) {
  const double band = 0.01, expected = kLinkInertia * (0.02 * 0.02 + band * band) / (2 * 0.2);
  // The band's share (band^2 against qd0^2) is a fifth of the distance: the law is seen.
  EXPECT_NEAR(coastingDistance(band, 10), expected, 2e-3 * expected);
  EXPECT_NEAR(coastingDistance(band, 40), expected, 2e-3 * expected);
  // A band the substep cannot step stably is refused, naming the key.
  try {
    coastingDistance(1e-5, 10);
    FAIL() << "a band of 1e-5 rad/s was accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("output_friction_band_rad_s"), std::string::npos)
        << err.what();
  }
}

TEST(Stiction, TheFrictionLevelFallsFromBreakawayAtRestToCoulombWithTheStribeckSpeed) {
  JointDriveTrain j;
  j.coulomb_friction = 1.0;
  j.errors.static_friction = 1.5;
  j.errors.stribeck_speed = 0.01;
  EXPECT_DOUBLE_EQ(j.frictionLevel(0.0), 1.5);
  EXPECT_NEAR(j.frictionLevel(0.01), 1.0 + 0.5 / M_E, 1e-12);
  EXPECT_NEAR(j.frictionLevel(0.1), 1.0, 1e-12);
  j.errors.static_friction = 0.0;  // off: Coulomb at every speed
  EXPECT_DOUBLE_EQ(j.frictionLevel(0.0), 1.0);
}

// A free link on a motor side with Coulomb friction 1 N m breaking away at 1.5;
// `presliding` > 0: the bristle model in place of the stick/slip impulse.
PlantModel stictionLink(double presliding = 0.0, int substeps = 10) {
  DriveTrainErrors e;
  e.static_friction = 1.5;
  e.stribeck_speed = 0.01;
  e.presliding = presliding;
  PlantModel m = freeLink(1e4, 0.01, 20.0, e);
  m.joints[0].coulomb_friction = 1.0;
  m.substeps_per_period = substeps;
  m.substep = 1e-3 / substeps;
  return m;
}

// The speed of a free link after its motor pushed it with `torque` for `seconds` from
// speed `v0` (link and motor together).
double linkSpeedAfter(double torque, double v0, double seconds, double presliding = 0.0) {
  const PlantModel m = stictionLink(presliding);
  ArmPlant plant(m);
  PlantState s;
  s.phid[0] = s.qd[0] = v0;
  PlantInput in{};
  in.motor_torque_target[0] = torque;
  const auto periods = static_cast<int>(seconds * 1e9 / static_cast<double>(m.period_ns));
  for (int i = 0; i < periods; ++i) plant.step(in, s);
  return s.qd[0];  // the link's: the light rotor may stick and slip against the spring
}

TEST(Stiction, AtRestAPushBetweenCoulombAndBreakawayDoesNotStartTheMotorButKeepsItGoing) {
  EXPECT_EQ(linkSpeedAfter(1.3, 0.0, 0.2), 0.0) << "stuck below the breakaway level";
  EXPECT_GT(linkSpeedAfter(1.6, 0.0, 0.2), 0.0) << "breaks away above it";
  // Already sliding, the same push beats the Coulomb level: the arm speeds up, by about
  // (1.3 - 1.0) N m over the link and rotor inertia.
  const double gain = linkSpeedAfter(1.3, 0.5, 0.2) - 0.5;
  EXPECT_NEAR(gain, 0.3 / (kLinkInertia + 0.01) * 0.2, 0.05 * gain);
}

TEST(Bristles, SlidingSteadilyTheyCarryTheCoulombAndStribeckLevel) {
  const JointDriveTrain j = stictionLink(1e-4).joints[0];
  for (const double v : {-0.5, -0.01, 0.003, 0.02, 2.0}) {
    double z = 0.0;
    for (int i = 0; i < 1000; ++i) z = bristleDrift(j, z, v, 0.01);
    EXPECT_NEAR(bristleTorque(j, z, v), std::copysign(j.frictionLevel(std::abs(v)), v), 1e-9)
        << "at " << v << " rad/s";
  }
}

struct Push {
  double phi;  // the motor's angle, rad at the joint
  double qd;   // the link's speed
};

// A push on the free link's motor from rest, ramped up over 0.2 s (slowly against the
// rotor on its bristles) and then held until `seconds`.
Push bristlePush(double torque, double seconds) {
  ArmPlant plant(stictionLink(1e-4));
  PlantState s;
  PlantInput in{};
  for (int i = 0; i < static_cast<int>(seconds * 1e3); ++i) {
    in.motor_torque_target[0] = torque * std::min(1.0, i * 1e-3 / 0.2);
    plant.step(in, s);
  }
  return {s.phi[0], s.qd[0]};
}

TEST(Bristles, BelowBreakawayAPushOnlyDeflectsThemAboveItTheMotorSlides) {
  const double p = 1e-4;
  // Rising monotonically, z' = v (1 - z / p): the motor's pre-sliding angle for a push
  // tau held by bristles of level g(0) is -p ln(1 - tau / g(0)), 0.41 p at a third.
  EXPECT_NEAR(bristlePush(0.5, 0.4).phi, -p * std::log(1.0 - 0.5 / 1.5), 0.05 * p);
  // Between Coulomb (1.0) and breakaway (1.5) it still holds, a few p deflected.
  const Push held = bristlePush(1.3, 0.4), later = bristlePush(1.3, 0.6);
  EXPECT_LT(held.phi, 5.0 * p);
  EXPECT_LT(later.phi - held.phi, 0.5 * p) << "creeps, but does not slide";
  EXPECT_LT(std::abs(later.qd), 1e-4);
  EXPECT_GT(bristlePush(1.6, 0.4).phi, 100.0 * p) << "above breakaway it slides";
}

TEST(Bristles, SlidingAPushBeyondTheCoulombLevelSpeedsTheArmUpAsWithoutThem) {
  const double gain = linkSpeedAfter(1.3, 0.5, 0.2, 1e-4) - 0.5;
  EXPECT_NEAR(gain, 0.3 / (kLinkInertia + 0.01) * 0.2, 0.05 * gain);
}

// The link's angle after 0.4 s of a 5 Hz sine push of 3 N m on the stiction joint: the
// motor reverses ten times against its friction.
double reversingLinkAngle(double presliding, int substeps) {
  ArmPlant plant(stictionLink(presliding, substeps));
  PlantState s;
  PlantInput in{};
  for (int i = 0; i < 400; ++i) {
    in.motor_torque_target[0] = 3.0 * std::sin(2.0 * M_PI * 5.0 * i * 1e-3);
    plant.step(in, s);
  }
  return s.q[0];
}

// The order of the errors at 10 and 40 substeps per period against 320.
double reversalOrder(double presliding) {
  const double reference = reversingLinkAngle(presliding, 320);
  const double e1 = std::abs(reversingLinkAngle(presliding, 10) - reference),
               e4 = std::abs(reversingLinkAngle(presliding, 40) - reference);
  return std::log2(e1 / e4) / 2.0;
}

TEST(Bristles, ThroughReversalsTheJointConvergesFasterThanTheStickSlipImpulse) {
  EXPECT_NEAR(reversalOrder(0.0), 1.0, 0.25) << "the impulse: first order";
  EXPECT_GT(reversalOrder(1e-4), 1.6);
}

TEST(Cogging, AtRestTheRotorFeelsTheCoggingTorqueOfItsAngle) {
  JointDriveTrain j;
  j.gear_ratio = 100.0;
  j.errors.cogging = {0.01, 36.0, 0.4};
  j.errors.ripple = {0.02, 24.0, 0.0};
  for (const double phi : {0.0, 0.001, 0.013}) {
    const double theta_m = 100.0 * phi;
    EXPECT_DOUBLE_EQ(shaftTorque(j, 0.0, phi), 0.01 * std::sin(36.0 * theta_m + 0.4));
    EXPECT_DOUBLE_EQ(shaftTorque(j, 1.0, phi) - shaftTorque(j, 0.0, phi),
                     1.0 + 0.02 * std::sin(24.0 * theta_m));
  }
  // On the plant: a free rotor at rest, no current, starts to turn with cogging / B.
  DriveTrainErrors e;
  e.cogging = {0.01, 36.0, 0.4};
  ArmPlant plant(freeLink(2000.0, 0.01, 0.0, e));
  PlantState s;
  plant.step(PlantInput{}, s);
  const double a_expected = 0.01 * std::sin(0.4) / 0.01;  // gear ratio 1: B = J_rotor
  EXPECT_NEAR(s.phid[0] / 1e-3, a_expected, 0.05 * a_expected);
}

TEST(Equilibrium, AnArmWithLostMotionAndTransmissionErrorRestsWhereItIsPut) {
  PlantModel m = freeLink(2000.0, 0.01, 20.0);
  m.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  m.joints[0].errors.backlash = 5.0 * kArcmin;
  m.joints[0].errors.transmission[1] = {0.3 * kArcmin, 1.0, 0.7};
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({1.0}, 0.0);  // loaded by gravity on one flank
  const PlantState start = s;
  PlantInput in{};
  in.brake[0] = true;
  for (int i = 0; i < 500; ++i) plant.step(in, s);
  EXPECT_NEAR(s.q[0], start.q[0], 1e-9);
}

TEST(AsBuiltGeometry, JointFramesMoveByTheirSpreadAndTheOtherDrawsStayAsTheyWere) {
  EmulatorConfig c =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  c.as_built.joint_origin_m = c.as_built.joint_offset_rad = c.as_built.axis_tilt_rad = 0.0;
  const AsBuilt flat = applyAsBuilt(c);
  c.as_built.joint_origin_m = 1e-3;
  c.as_built.axis_tilt_rad = c.as_built.joint_offset_rad = 2e-3;
  const AsBuilt bent = applyAsBuilt(c);
  double shift2 = 0.0, turn2 = 0.0;
  const size_t n = c.plant.robot.joints.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = flat.plant.robot.joints[i];
    const auto& b = bent.plant.robot.joints[i];
    EXPECT_EQ(flat.plant.robot.links[i].mass, bent.plant.robot.links[i].mass);
    EXPECT_EQ(flat.plant.joints[i].stiffness, bent.plant.joints[i].stiffness);
    shift2 += (b.origin.translation() - a.origin.translation()).squaredNorm();
    turn2 +=
        std::pow(Eigen::AngleAxisd(a.origin.linear().transpose() * b.origin.linear()).angle(), 2);
  }
  // Three coordinates of 1 mm and three angles of 2 mrad per joint: RMS per joint
  // sqrt(3) mm and sqrt(3) 2 mrad, within what five joints' draws allow.
  const double joints = static_cast<double>(n);
  const double shift_rms = std::sqrt(shift2 / joints), turn_rms = std::sqrt(turn2 / joints);
  EXPECT_GT(shift_rms, 0.4 * std::sqrt(3.0) * 1e-3);
  EXPECT_LT(shift_rms, 2.0 * std::sqrt(3.0) * 1e-3);
  EXPECT_GT(turn_rms, 0.4 * std::sqrt(3.0) * 2e-3);
  EXPECT_LT(turn_rms, 2.0 * std::sqrt(3.0) * 2e-3);
}

TEST(AsBuiltGeometry, TheSimulationModelIsTheUnitWithIdealReducersMotorsAndGeometry) {
  const std::string dir = std::string(HIL_SOURCE_DIR) + "/configs/emulator/";
  const EmulatorConfig real = loadEmulatorConfig(dir + "dobdpf.yaml");
  const EmulatorConfig ideal = loadEmulatorConfig(dir + "dobdpf_simulation.yaml");
  ASSERT_EQ(real.plant.joints.size(), ideal.plant.joints.size());
  for (size_t i = 0; i < real.plant.joints.size(); ++i) {
    EXPECT_GT(real.plant.joints[i].errors.backlash, 0.0);
    EXPECT_GT(real.plant.joints[i].errors.cogging.amplitude, 0.0);
    EXPECT_EQ(ideal.plant.joints[i].errors.backlash, 0.0);
    EXPECT_EQ(ideal.plant.joints[i].errors.output_friction, 0.0);
    EXPECT_EQ(ideal.plant.joints[i].errors.cogging.amplitude, 0.0);
    EXPECT_EQ(ideal.plant.joints[i].stiffness, real.plant.joints[i].stiffness);
  }
  EXPECT_EQ(ideal.as_built.joint_origin_m, 0.0);
  EXPECT_GT(real.as_built.joint_origin_m, 0.0);
}

// A rotor B and a free link J on a spring k, released with the spring wound by d0: the
// relative angle swings as d0 cos(omega t), omega^2 = k (1/B + 1/J), and momentum holds
// the link at q = B (d0 - x) / (B + J). The largest error of q over 50 ms at substep h.
double elasticJointError(int substeps, PlantModel::Integrator integrator) {
  const double B = 0.01, k = 1000.0, d0 = 1e-3;
  PlantModel m = freeLink(k, B, 0.0);
  m.integrator = integrator;
  m.substeps_per_period = substeps;
  m.substep = 1e-3 / substeps;
  ArmPlant plant(m);
  PlantState s;
  s.phi[0] = d0;
  const double omega = std::sqrt(k * (1.0 / B + 1.0 / kLinkInertia));
  double worst = 0.0;
  for (int step = 1; step <= 50; ++step) {
    plant.step(PlantInput{}, s);
    const double x = d0 * std::cos(omega * step * 1e-3);
    worst = std::max(worst, std::abs(s.q[0] - B * (d0 - x) / (B + kLinkInertia)));
  }
  return worst;
}

// The order p of a scheme from its errors at h, h/2 and h/4: e(h) / e(h/2) = 2^p.
void expectOrder(PlantModel::Integrator integrator, double order) {
  const double e1 = elasticJointError(10, integrator), e2 = elasticJointError(20, integrator),
               e4 = elasticJointError(40, integrator);
  const double order_12 = std::log2(e1 / e2), order_24 = std::log2(e2 / e4);
  EXPECT_NEAR(order_12, order, 0.15) << e1 << " " << e2 << " " << e4;
  EXPECT_NEAR(order_24, order, 0.15) << e1 << " " << e2 << " " << e4;
}

TEST(Convergence, AnElasticJointByVelocityVerletConvergesAtSecondOrder) {
  expectOrder(PlantModel::Integrator::kVerlet, 2.0);
  // And it is more accurate where it matters: at the default 0.1 ms substep.
  EXPECT_LT(elasticJointError(10, PlantModel::Integrator::kVerlet),
            0.1 * elasticJointError(10, PlantModel::Integrator::kSemiImplicitEuler));
}

TEST(Convergence, TheSemiImplicitEulerStepItReplacedConvergesAtFirstOrder) {
  expectOrder(PlantModel::Integrator::kSemiImplicitEuler, 1.0);
}

}  // namespace
}  // namespace hil::emu
