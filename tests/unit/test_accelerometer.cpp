// The accelerometer against analytic results: the specific force of a point on a swinging
// pendulum (radial -omega^2 r and tangential alpha r, less gravity, in the link's axes),
// a joint driven from rest by a constant torque in a horizontal plane, and its rate,
// latency, noise, bias, range and resolution; the hand of the 2-link arm falling in its
// vertical plane.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/sensors/accelerometer.h"

namespace hil::emu {
namespace {

constexpr double kG = 9.81, kM = 1.0, kLc = 0.5, kIcom = 0.001, kR = 1.0;
constexpr double kIpivot = kM * kLc * kLc + kIcom;  // tests/data/pendulum.urdf about its axis

PlantModel pendulum() {
  PlantModel m;
  m.robot = loadRobotDescription(std::string(HIL_TEST_DATA) + "/pendulum.urdf");
  JointDriveTrain j;
  j.kind = JointDriveTrain::Kind::kRigid;
  j.gear_ratio = 1.0;
  j.rotor_inertia = 1e-9;  // no armature to speak of
  j.brake = false;
  m.joints = {j};
  return m;
}

AccelerometerParams atTheFlange() {
  AccelerometerParams p;
  p.name = "tip";
  p.mounted_on = "arm";
  p.link = 0;
  p.at = Eigen::Vector3d(0, 0, -kR);  // the flange point, 1 m below the hinge
  return p;
}

// The specific force in the link's axes of the point r below the hinge, turned by theta
// about y, turning at omega with alpha, in gravity g (world).
Eigen::Vector3d analytic(double theta, double omega, double alpha, const Eigen::Vector3d& g) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d r = rot * Eigen::Vector3d(0, 0, -kR);
  const Eigen::Vector3d w = omega * Eigen::Vector3d::UnitY(), a = alpha * Eigen::Vector3d::UnitY();
  return rot.transpose() * (a.cross(r) + w.cross(w.cross(r)) - g);
}

// Over 4 s of swinging from 0.6 rad: the largest difference between the reading and the
// specific force of the pendulum's own equation at the state the plant returns, and the
// largest reading.
std::pair<double, double> swingingReadingError(PlantModel::Integrator integrator) {
  PlantModel m = pendulum();
  m.integrator = integrator;
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({0.6}, 0.0);
  s.motor_torque[0] = 0.0;
  Accelerometer acc(atTheFlange());
  std::array<SensorSample, 1> out{};
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const FlangeTruth f = plant.step(PlantInput{}, s);
    acc.measure({s.time_ns, s, plant, f}, out);
    EXPECT_TRUE(out[0].valid);
    EXPECT_EQ(out[0].value_count, 3);
    // The pendulum's own equation at this state: I theta'' = -m g l_c sin theta.
    const double alpha = -kM * kG * kLc * std::sin(s.q[0]) / kIpivot;
    const Eigen::Vector3d want = analytic(s.q[0], s.qd[0], alpha, plant.model().gravity);
    const Eigen::Vector3d got(out[0].values[0], out[0].values[1], out[0].values[2]);
    worst = std::max(worst, (got - want).norm());
    largest = std::max(largest, got.norm());
  }
  return {worst, largest};
}

TEST(Accelerometer, ASwingingPendulumsPointReadsItsSpecificForce) {
  // Euler's acceleration is that of the last substep's start, h = 0.1 ms before the
  // state it is compared at: the difference is at most the jerk times h times r,
  // (m g l_c / I) omega_max h r with omega_max = sqrt(2 (m g l_c / I) (1 - cos 0.6)).
  const double k = kM * kG * kLc / kIpivot;
  const double bound = k * std::sqrt(2 * k * (1 - std::cos(0.6))) * 1e-4 * kR;
  const auto [euler, euler_largest] =
      swingingReadingError(PlantModel::Integrator::kSemiImplicitEuler);
  EXPECT_LT(euler, bound);
  EXPECT_GT(euler, 0.1 * bound) << "the bound is tight, not loose";
  EXPECT_GT(euler_largest, 12.0) << "it swung: the centripetal part shows";
  // Verlet's is that of the step's end, its velocity Euler-predicted: O(h^2), not O(h).
  const auto [verlet, verlet_largest] = swingingReadingError(PlantModel::Integrator::kVerlet);
  EXPECT_LT(verlet, 1e-3 * bound);
  EXPECT_GT(verlet_largest, 12.0);
}

TEST(Accelerometer, AConstantTorqueInAHorizontalPlaneReadsAlphaRAndOmegaSquaredR) {
  PlantModel m = pendulum();
  m.gravity = Eigen::Vector3d(0, -kG, 0);  // along the joint axis: no torque from it
  ArmPlant plant(m);
  PlantState s = plant.equilibrium({0.0}, 0.0);
  Accelerometer acc(atTheFlange());
  std::array<SensorSample, 1> out{};
  PlantInput in;
  const double tau = 0.5;
  in.motor_torque_target[0] = tau;
  const double alpha = tau / (kIpivot + 1e-9);
  for (int k = 1; k <= 400; ++k) {
    const FlangeTruth f = plant.step(in, s);
    acc.measure({s.time_ns, s, plant, f}, out);
    const double t = static_cast<double>(s.time_ns) * 1e-9;
    // Link axes: x tangential (positive rotation about y moves -z towards -x: the
    // tangential acceleration alpha r points along -x... of the turned frame), z along the
    // link away from the point, y the joint axis carrying -g = +9.81.
    const Eigen::Vector3d want = analytic(s.q[0], alpha * t, alpha, m.gravity);
    EXPECT_NEAR(out[0].values[0], want.x(), 1e-6) << k;
    EXPECT_NEAR(out[0].values[1], kG, 1e-9) << k;
    EXPECT_NEAR(out[0].values[2], want.z(), 1e-6) << k;
    EXPECT_NEAR(std::abs(out[0].values[0]), alpha * kR, 1e-6);
    EXPECT_NEAR(out[0].values[2], (alpha * t) * (alpha * t) * kR,
                1e-3 + 1e-3 * t * t * alpha * alpha);
  }
}

// The 2-link arm (planar_2link.urdf, l1 = 0.25 m, both axes -y) falls from its home in the
// vertical plane; the sensor 0.25 m out along the forearm reads R^T (a - g), with a the
// textbook two-link point acceleration J q'' + J' q' from the plant's own joint states
// and R the forearm's turn by q1 + q2 about -y.
TEST(Accelerometer, TheHandOfTheFallingTwoLinkArmReadsItsSpecificForce) {
  EmulatorConfig cfg =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/planar_2link.yaml");
  for (auto& j : cfg.plant.joints) j.coulomb_friction = j.viscous_friction = 0.0;
  ArmPlant plant(cfg.plant);
  PlantState s = plant.equilibrium(cfg.plant.home, 0.0);
  AccelerometerParams p;
  p.mounted_on = "link2";
  p.link = 1;
  p.at = Eigen::Vector3d(0.25, 0.0, 0.0);
  p.channels = {0, 2};
  Accelerometer acc(p);
  std::array<SensorSample, 1> out{};
  const PlantInput in;  // drives off, brakes released
  const double l1 = 0.25, r = 0.25;
  double largest = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const FlangeTruth f = plant.step(in, s);
    acc.measure({s.time_ns, s, plant, f}, out);
    const double q1 = s.q[0], q12 = s.q[0] + s.q[1], w1 = s.qd[0], w12 = s.qd[0] + s.qd[1];
    const double a1 = s.qdd[0], a12 = s.qdd[0] + s.qdd[1];
    // x = l1 cos q1 + r cos q12, z = l1 sin q1 + r sin q12, differentiated twice.
    const Eigen::Vector3d a(-l1 * (a1 * std::sin(q1) + w1 * w1 * std::cos(q1)) -
                                r * (a12 * std::sin(q12) + w12 * w12 * std::cos(q12)),
                            0.0,
                            l1 * (a1 * std::cos(q1) - w1 * w1 * std::sin(q1)) +
                                r * (a12 * std::cos(q12) - w12 * w12 * std::sin(q12)));
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(q12, -Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d want = rot.transpose() * (a - cfg.plant.gravity);
    ASSERT_TRUE(out[0].valid);
    EXPECT_NEAR(out[0].values[0], want.x(), 1e-6) << k;
    EXPECT_NEAR(out[0].values[1], want.z(), 1e-6) << k;
    largest = std::max(largest, a.norm());
  }
  EXPECT_GT(largest, 2.0) << "the arm must really move";
  EXPECT_GT(s.q[0], -2.0) << "and not have reached its end stop";
}

TEST(Accelerometer, RateLatencyNoiseBiasRangeAndResolution) {
  ArmPlant plant(pendulum());
  PlantState s = plant.equilibrium({0.0}, 0.0);  // hanging at rest: +g up, along link -z
  AccelerometerParams p = atTheFlange();
  p.channels = {0, 2};
  p.period_ns = 10'000'000;  // 100 Hz
  p.latency_ns = 20'000'000;
  p.noise_mps2 = 0.0;
  p.bias_mps2 = Eigen::Vector3d(0.05, 0.0, -0.03);
  p.range_mps2 = 19.62;
  p.resolution_bits = 12;
  Accelerometer acc(p);
  std::vector<SensorInfo> info;
  acc.describe(info);
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].channels, (std::vector<std::string>{"x", "z"}));
  EXPECT_DOUBLE_EQ(info[0].rate_hz, 100.0);
  std::array<SensorSample, 1> out{};
  const double lsb = 2 * 19.62 / 4096.0;
  for (int k = 1; k <= 100; ++k) {
    const FlangeTruth f = plant.step(PlantInput{}, s);
    acc.measure({s.time_ns, s, plant, f}, out);
    // Samples on its own 10 ms grid (the first when the first period ends, at 1 ms),
    // each delivered 20 ms late.
    if (s.time_ns < 21'000'000) {
      EXPECT_FALSE(out[0].valid) << "before its latency has passed";
      continue;
    }
    ASSERT_TRUE(out[0].valid) << s.time_ns;
    const int64_t due = s.time_ns - 20'000'000;
    EXPECT_EQ(out[0].sample_time_ns, due < 10'000'000 ? 1'000'000 : due / 10'000'000 * 10'000'000);
    EXPECT_NEAR(out[0].values[0], 0.05, lsb / 2 + 1e-9);
    EXPECT_NEAR(out[0].values[1], kG - 0.03, lsb / 2 + 1e-9);
    EXPECT_NEAR(std::remainder(out[0].values[1], lsb), 0.0, 1e-9) << "on the 12-bit grid";
  }
  // Beyond the range the reading saturates.
  p.range_mps2 = 5.0;
  p.resolution_bits = 0;
  p.latency_ns = 0;
  Accelerometer small(p);
  small.measure({s.time_ns, s, plant, plant.flange(s)}, out);
  EXPECT_DOUBLE_EQ(out[0].values[1], 5.0);
  // Noise: its RMS over many samples.
  p = atTheFlange();
  p.noise_mps2 = 0.02;
  Accelerometer noisy(p), again(p);
  double sum2 = 0.0;
  std::array<SensorSample, 1> other{};
  for (int k = 0; k < 4000; ++k) {
    s.time_ns += 1'000'000;
    noisy.measure({s.time_ns, s, plant, plant.flange(s)}, out);
    again.measure({s.time_ns, s, plant, plant.flange(s)}, other);
    sum2 += std::pow(out[0].values[2] - kG, 2);
    ASSERT_EQ(out[0].values, other[0].values) << "same seed, same noise";
  }
  EXPECT_NEAR(std::sqrt(sum2 / 4000.0), 0.02, 0.002);
}

// A real part's sensitivity: scale-factor errors on the diagonal, non-orthogonal axes
// off it. Swinging, each reading is the ideal one through that matrix.
TEST(Accelerometer, ScaleFactorAndCrossAxisErrorsActThroughTheSensitivityMatrix) {
  ArmPlant plant(pendulum());
  PlantState s = plant.equilibrium({0.6}, 0.0);
  s.motor_torque[0] = 0.0;
  AccelerometerParams p = atTheFlange();
  Accelerometer ideal(p);
  p.scale_factor_rel = Eigen::Vector3d(0.01, -0.02, 0.03);
  p.cross_axis_rel = Eigen::Vector3d(0.004, -0.002, 0.001);  // x-y, y-z, z-x
  Accelerometer real(p);
  Eigen::Matrix3d sens;
  sens << 1.01, 0.004, 0.001, 0.004, 0.98, -0.002, 0.001, -0.002, 1.03;
  EXPECT_EQ(real.sensitivity(), sens);
  std::array<SensorSample, 1> a{}, b{};
  for (int k = 0; k < 500; ++k) {
    const FlangeTruth f = plant.step(PlantInput{}, s);
    ideal.measure({s.time_ns, s, plant, f}, a);
    real.measure({s.time_ns, s, plant, f}, b);
    const Eigen::Vector3d want =
        sens * Eigen::Vector3d(a[0].values[0], a[0].values[1], a[0].values[2]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b[0].values[i], want[i], 1e-12) << k;
  }
  EXPECT_GT(std::abs(b[0].values[1]), 0.01) << "the x-z swing leaks into y";
}

// The internal low-pass: each reading is the ideal one through a first-order filter of
// bandwidth f_c, stepped exactly over each period (y += (1 - exp(-2 pi f_c dt)) (u - y)),
// starting on its first input. Sampled at 100 Hz, it lags a swing the ideal part follows.
TEST(Accelerometer, ABandwidthIsAFirstOrderLowPassOfTheSpecificForce) {
  ArmPlant plant(pendulum());
  PlantState s = plant.equilibrium({0.6}, 0.0);
  s.motor_torque[0] = 0.0;
  AccelerometerParams p = atTheFlange();
  p.period_ns = 10'000'000;
  Accelerometer ideal(p);
  p.bandwidth_hz = 5.0;
  Accelerometer slow(p);
  std::array<SensorSample, 1> a{}, b{};
  const double gain = 1.0 - std::exp(-2.0 * M_PI * 5.0 * 1e-3);  // per 1 ms period
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  double lag = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const FlangeTruth f = plant.step(PlantInput{}, s);
    const Eigen::Vector3d u = ideal.specificForce({s.time_ns, s, plant, f});
    y = k == 0 ? u : Eigen::Vector3d(y + gain * (u - y));
    ideal.measure({s.time_ns, s, plant, f}, a);
    slow.measure({s.time_ns, s, plant, f}, b);
    if (b[0].sample_time_ns != s.time_ns) continue;  // between its own samples
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b[0].values[i], y[i], 1e-9) << k;
    lag = std::max(lag, std::abs(b[0].values[0] - a[0].values[0]));
  }
  EXPECT_GT(lag, 0.5) << "m/s^2: a 5 Hz part lags a 0.7 Hz swing's harmonics";
  // The filter's state is part of the sensor's snapshot: restored into a fresh part
  // mid-swing, it reads on bit for bit.
  std::vector<uint8_t> saved;
  StateArchive out = StateArchive::saving(saved);
  slow.visitState(out);
  Accelerometer restored(p);
  StateArchive in = StateArchive::loading(saved);
  restored.visitState(in);
  ASSERT_TRUE(in.ok() && in.atEnd());
  std::array<SensorSample, 1> c{};
  for (int k = 0; k < 300; ++k) {
    const FlangeTruth f = plant.step(PlantInput{}, s);
    slow.measure({s.time_ns, s, plant, f}, b);
    restored.measure({s.time_ns, s, plant, f}, c);
    ASSERT_EQ(b[0].values, c[0].values) << k;
  }
}

}  // namespace
}  // namespace hil::emu
