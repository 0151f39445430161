// The command's path on its own: a command reaches the drives in the period after it
// arrives, the drives scale it, the watchdog takes the torque off after its periods
// without one and puts the brakes on, a stale sequence is refused, the quick stop brakes
// the rotor against its speed.
#include <gtest/gtest.h>

#include "hil/emu/drives/drive_path.h"

namespace hil::emu {
namespace {

constexpr int64_t kPeriodNs = 1'000'000;

// One analog joint, 2 N m at 10 V, ideal DAC, a brake; the watchdog at 3 periods.
DrivePathSetting oneJoint(drive::WatchdogReaction reaction = drive::WatchdogReaction::kTorqueOff) {
  DrivePathSetting s;
  s.watchdog_periods = 3;
  s.watchdog_reaction = reaction;
  DriveJointSetting j;
  j.drive.rated_torque = 2.0;
  j.drive.dac_bits = 0;
  j.reflected_inertia = 0.5;
  j.gear_ratio = 100.0;
  j.brake = true;
  s.joints = {j};
  return s;
}

DriveCommandFrame command(uint64_t sequence, double volts) {
  DriveCommandFrame c;
  c.sequence = sequence;
  c.joint_count = 1;
  c.enable = true;
  c.voltage[0] = volts;
  return c;
}

PlantState at(uint64_t step) {
  PlantState s;
  s.step = step;
  s.time_ns = static_cast<int64_t>(step) * kPeriodNs;
  return s;
}

TEST(DrivePath, ACommandDrivesThePeriodAfterItArrivesAndTheWatchdogTakesItOff) {
  DrivePath path(oneJoint());
  const FaultEffects none;
  PlantInput in = path.period(none, at(0));
  EXPECT_EQ(in.motor_torque_target[0], 0.0);
  EXPECT_TRUE(in.brake[0]) << "no controller yet: drives off, brake on";
  path.accept(command(1, 5.0), 1, {});
  in = path.period(none, at(1));
  EXPECT_DOUBLE_EQ(in.motor_torque_target[0], 1.0);  // 5 V of 10: half of 2 N m
  EXPECT_FALSE(in.brake[0]);
  EXPECT_NE(path.status()[0] & status_bit::kEnabled, 0u);
  EXPECT_EQ(path.following().sequence, 1u);
  EXPECT_EQ(path.counters().commands_applied, 1u);
  for (uint64_t step = 2; step <= 4; ++step) in = path.period(none, at(step));
  EXPECT_TRUE(path.watchdogTripped()) << "three periods without a command";
  EXPECT_EQ(in.motor_torque_target[0], 0.0);
  EXPECT_TRUE(in.brake[0]);
  EXPECT_NE(path.status()[0] & status_bit::kWatchdog, 0u);
  EXPECT_NE(path.faultWord() & fault_bit::kWatchdog, 0u);
  EXPECT_EQ(path.counters().watchdog_trips, 1u);
  EXPECT_TRUE(path.takeWatchdogTrip());
  EXPECT_FALSE(path.takeWatchdogTrip()) << "taken once";
}

TEST(DrivePath, ASequenceNotNewerThanTheLastIsRefusedBeforeItReachesTheDrives) {
  DrivePath path(oneJoint());
  WireError e;
  ASSERT_TRUE(path.validate(command(7, 1.0), e)) << e.message;
  path.accept(command(7, 1.0), 0, {});
  EXPECT_FALSE(path.validate(command(7, 1.0), e));
  EXPECT_EQ(e.code, ErrorCode::kStaleSequence);
  path.beginSession();
  EXPECT_TRUE(path.validate(command(1, 1.0), e)) << "a new session numbers from 1 again";
}

// After the trip the drive's speed loop decelerates the rotor: the torque is the last
// one less B phi' / (N t_decay), t_decay a quarter of quick_stop_s (0.2 s by default).
TEST(DrivePath, TheQuickStopBrakesTheRotorAgainstItsSpeed) {
  DrivePath path(oneJoint(drive::WatchdogReaction::kQuickStop));
  const FaultEffects none;
  path.accept(command(1, 5.0), 0, {});
  (void)path.period(none, at(0));
  PlantInput in;
  PlantState moving = at(1);
  moving.phid[0] = 0.01;  // rad/s at the joint
  for (uint64_t step = 1; step <= 3; ++step) {
    moving.step = step;
    moving.time_ns = static_cast<int64_t>(step) * kPeriodNs;
    in = path.period(none, moving);
  }
  ASSERT_TRUE(path.watchdogTripped());
  const double expected = 1.0 - 0.5 * 0.01 / (100.0 * 0.05);
  EXPECT_NEAR(in.motor_torque_target[0], expected, 1e-12);
  EXPECT_FALSE(in.brake[0]) << "powered through the ramp";
}

}  // namespace
}  // namespace hil::emu
