// Drive: +-10 V linear in the rated torque, saturation, enable. Encoder: counts and gear,
// the disc's interpolation error and eccentricity.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "hil/emu/config/as_built.h"
#include "hil/emu/drives/drive.h"
#include "hil/emu/sensors/encoder.h"

namespace hil::emu {
namespace {

TEST(Drive, TorqueIsLinearInTheRatedTorqueUpToTheLimit) {
  DriveParams p;
  p.rated_torque = 2.39;
  p.dac_bits = 0;
  const Drive d(p);
  EXPECT_DOUBLE_EQ(d.torque(10.0, true).torque, 2.39);
  EXPECT_DOUBLE_EQ(d.torque(-5.0, true).torque, -1.195);
  EXPECT_EQ(d.torque(5.0, true).status & status_bit::kSaturated, 0u);
  const DriveOutput sat = d.torque(11.5, true);
  EXPECT_DOUBLE_EQ(sat.torque, 2.39);
  EXPECT_NE(sat.status & status_bit::kSaturated, 0u);
  EXPECT_DOUBLE_EQ(d.torque(-11.5, true).torque, -2.39);
}

TEST(Drive, ADisabledDriveGivesNoTorque) {
  DriveParams p;
  p.offset_v = 0.01;
  const Drive d(p);
  EXPECT_EQ(d.torque(7.0, false).torque, 0.0);
  EXPECT_EQ(d.torque(7.0, false).status & status_bit::kEnabled, 0u);
  EXPECT_NE(d.torque(7.0, true).status & status_bit::kEnabled, 0u);
}

TEST(Drive, DacQuantizesToItsLeastSignificantBit) {
  DriveParams p;
  p.rated_torque = 1.0;
  p.dac_bits = 16;
  const Drive d(p);
  const double lsb = 20.0 / 65536.0;
  EXPECT_DOUBLE_EQ(d.torque(0.4 * lsb, true).torque, 0.0);
  EXPECT_DOUBLE_EQ(d.torque(0.6 * lsb, true).torque, lsb / 10.0);
}

TEST(Drive, ADigitalDriveTakesPerMilleOfRatedTorqueLimitedAtItsMaximum) {
  DriveParams p;
  p.interface = CommandInterface::kDigitalTorque;
  p.rated_torque = 0.08;
  p.max_torque_permille = 2500;
  p.offset_v = 0.3;  // an analog offset: a digital drive has no analog input
  p.gain = 1.01;
  const Drive d(p);
  EXPECT_DOUBLE_EQ(d.torque(1000.0, true).torque, 1.01 * 0.08);
  EXPECT_DOUBLE_EQ(d.torque(-250.0, true).torque, 1.01 * -0.25 * 0.08);
  EXPECT_EQ(d.torque(2500.0, true).status & status_bit::kSaturated, 0u);
  const DriveOutput sat = d.torque(3000.0, true);
  EXPECT_DOUBLE_EQ(sat.torque, 1.01 * 2.5 * 0.08);
  EXPECT_NE(sat.status & status_bit::kSaturated, 0u);
  EXPECT_EQ(d.torque(900.0, false).torque, 0.0);
}

TEST(Encoder, CountsAreTheMotorAngleQuantizedAndTheGearMapsThemBack) {
  EncoderParams p;
  p.counts_per_rev = 1u << 20;
  p.gear_ratio = 100.0;
  const Encoder e(p);
  // One joint revolution is 100 motor revolutions.
  EXPECT_EQ(e.counts(2 * M_PI), 100 * (int64_t{1} << 20));
  // Half a count rounds; the joint resolution is 2 pi / (2^20 * 100).
  const double count_at_joint = 2 * M_PI / (1048576.0 * 100.0);
  EXPECT_EQ(e.counts(0.49 * count_at_joint), 0);
  EXPECT_EQ(e.counts(0.51 * count_at_joint), 1);
  EXPECT_EQ(e.counts(-3.2 * count_at_joint), -3);
  // The controller's mapping recovers the joint angle within half a count.
  for (double q : {-2.9, -0.3, 0.0, 1e-5, 1.2345, 2.9}) {
    const double back = static_cast<double>(e.counts(q)) / 1048576.0 * 2 * M_PI / 100.0;
    EXPECT_LE(std::abs(back - q), 0.5 * count_at_joint + 1e-15);
  }
}

TEST(Encoder, OffsetShiftsTheZero) {
  EncoderParams p;
  p.offset_rad = 2 * M_PI / 1048576.0 * 10;  // ten counts at the motor
  EXPECT_EQ(Encoder(p).counts(0.0), 10);
}

constexpr double kArcsec = M_PI / (180.0 * 3600.0);

// The counts of an ideal disc, as the encoder computed them before it had errors.
int64_t idealCounts(const EncoderParams& p, double phi) {
  return std::llround((p.gear_ratio * phi + p.offset_rad) / (2.0 * M_PI) *
                      static_cast<double>(p.counts_per_rev));
}

// a sin(theta) + b cos(theta) + c fitted to `error` over theta = 2 pi k / n (least squares
// on a full period: the projections), k = 0..n-1.
std::array<double, 3> fitOncePerPeriod(const std::vector<double>& error) {
  std::array<double, 3> f{0.0, 0.0, 0.0};
  const double n = static_cast<double>(error.size());
  for (size_t k = 0; k < error.size(); ++k) {
    const double theta = 2.0 * M_PI * static_cast<double>(k) / n;
    f[0] += 2.0 / n * error[k] * std::sin(theta);
    f[1] += 2.0 / n * error[k] * std::cos(theta);
    f[2] += error[k] / n;
  }
  return f;
}

TEST(Encoder, WithoutDiscErrorsTheCountsAreExactlyThoseOfAnIdealDisc) {
  EncoderParams p;
  p.offset_rad = 0.0123;
  EncoderParams with_lines = p;
  with_lines.lines_per_rev = 2048;  // a period, but no amplitude
  for (const EncoderParams& q : {p, with_lines}) {
    const Encoder e(q);
    for (int k = -5000; k <= 5000; ++k) {
      const double phi = 1.234567e-4 * k + 1e-9 * (k % 7);
      ASSERT_EQ(e.counts(phi), idealCounts(q, phi)) << phi;
      ASSERT_EQ(e.discError(q.gear_ratio * phi), 0.0);
    }
  }
}

TEST(Encoder, EccentricityGivesAOncePerRevolutionErrorOfItsAmplitudeWithZeroMean) {
  EncoderParams p;
  p.eccentricity_rad = 20.0 * kArcsec;
  p.eccentricity_phase_rad = 0.7;
  const Encoder e(p);
  // Counts minus the true motor angle in counts, over one motor revolution.
  const int n = 4096;
  const double cpr = static_cast<double>(p.counts_per_rev);
  std::vector<double> error;
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * M_PI * k / n;
    error.push_back(static_cast<double>(e.counts(theta / p.gear_ratio)) - theta / (2 * M_PI) * cpr);
  }
  const auto [a, b, mean] = fitOncePerPeriod(error);
  const double amplitude_counts = p.eccentricity_rad / (2.0 * M_PI) * cpr;  // 16.2 counts
  EXPECT_NEAR(std::hypot(a, b), amplitude_counts, 0.05);
  EXPECT_NEAR(std::atan2(b, a), p.eccentricity_phase_rad, 0.01);
  EXPECT_NEAR(mean, 0.0, 0.05);
  // Nothing else: what the once-per-revolution term leaves is the quantisation.
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * M_PI * k / n;
    EXPECT_LE(std::abs(error[static_cast<size_t>(k)] - a * std::sin(theta) - b * std::cos(theta)),
              0.5 + 0.05)
        << k;
  }
  // At the joint the gear divides it: the same count error is 1/100 of the angle there.
  const double at_joint_rad = amplitude_counts / cpr * 2.0 * M_PI / p.gear_ratio;
  EXPECT_NEAR(at_joint_rad, 0.2 * kArcsec, 1e-12);
}

TEST(Encoder, InterpolationErrorIsPeriodicInTheLinePeriodWithItsTwoHarmonics) {
  EncoderParams p;
  p.lines_per_rev = 2048;
  p.interpolation_rad[0] = 4.0 * kArcsec;
  p.interpolation_rad[1] = 2.0 * kArcsec;
  p.interpolation_phase_rad[0] = 0.3;
  p.interpolation_phase_rad[1] = 1.1;
  const Encoder e(p);
  const double line = 2.0 * M_PI / 2048.0;
  // One line period later the error repeats, anywhere on the disc.
  for (int k = 0; k < 1000; ++k) {
    const double theta = 0.0061 * k;
    ASSERT_NEAR(e.discError(theta + line), e.discError(theta), 1e-16) << theta;
  }
  // Its spectrum over one line period: the 1st and 2nd harmonic at their amplitudes.
  for (int h = 1; h <= 3; ++h) {
    const int n = 512;
    std::vector<double> error;
    for (int k = 0; k < n; ++k) {
      const double theta = 5.0 + line * k / n;
      error.push_back(e.discError(theta));
    }
    double s = 0.0, c = 0.0;
    for (int k = 0; k < n; ++k) {
      const double x = 2.0 * M_PI * h * k / n;
      s += 2.0 / n * error[static_cast<size_t>(k)] * std::sin(x);
      c += 2.0 / n * error[static_cast<size_t>(k)] * std::cos(x);
    }
    const double expect = h <= 2 ? p.interpolation_rad[h - 1] : 0.0;
    EXPECT_NEAR(std::hypot(s, c), expect, 1e-3 * kArcsec) << "harmonic " << h;
  }
  // In counts: every line period is 512 counts later and bent the same way.
  const double count_rad = 2.0 * M_PI / static_cast<double>(p.counts_per_rev);
  double largest = 0.0;
  for (int k = 0; k < 512; ++k) {
    const double phi = (3.0 + (k + 0.37) * count_rad) / p.gear_ratio;
    ASSERT_EQ(e.counts(phi + line / p.gear_ratio) - e.counts(phi), 512) << k;
    largest = std::max(largest, std::abs(static_cast<double>(e.counts(phi) - idealCounts(p, phi))));
  }
  // 4" and 2" (3.2 and 1.6 counts) add up to 3.2 to 4.8 counts at the peak, depending on
  // their phases; less half a count of rounding.
  EXPECT_GE(largest, 2.7);
}

TEST(Encoder, TheDiscsPhasesAreSeededAsBuiltAndSwitchingTheErrorsOffChangesNoOtherDeviation) {
  EmulatorConfig c =
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
  ASSERT_EQ(c.encoders[0].lines_per_rev, 2048u);  // as the shipped config reads
  EXPECT_EQ(c.encoders[4].eccentricity_rad, 9.7e-5);
  const AsBuilt a = applyAsBuilt(c), again = applyAsBuilt(c);
  EmulatorConfig ideal = c;
  for (EncoderParams& e : ideal.encoders) e = EncoderParams{e.counts_per_rev, e.gear_ratio};
  const AsBuilt b = applyAsBuilt(ideal);
  c.as_built.seed += 1;
  const AsBuilt other = applyAsBuilt(c);
  for (size_t k = 0; k < a.encoders.size(); ++k) {
    const EncoderParams& e = a.encoders[k];
    EXPECT_EQ(e.offset_rad, b.encoders[k].offset_rad) << k;
    EXPECT_EQ(a.drives[k].gain, b.drives[k].gain) << k;
    EXPECT_EQ(a.drives[k].offset_v, b.drives[k].offset_v) << k;
    EXPECT_EQ(e.eccentricity_phase_rad, again.encoders[k].eccentricity_phase_rad) << k;
    EXPECT_NE(e.eccentricity_phase_rad, other.encoders[k].eccentricity_phase_rad) << k;
    EXPECT_GE(e.eccentricity_phase_rad, 0.0);
    EXPECT_LT(e.eccentricity_phase_rad, 2.0 * M_PI);
    if (k > 0) {
      EXPECT_NE(e.eccentricity_phase_rad, a.encoders[k - 1].eccentricity_phase_rad);
    }
  }
}

}  // namespace
}  // namespace hil::emu
