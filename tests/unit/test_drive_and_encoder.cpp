// Drive: +-10 V linear in the rated torque, saturation, enable. Encoder: counts and gear.
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace hil::emu
