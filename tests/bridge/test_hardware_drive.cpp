// The bridge's drive interface on the fake back end, without sockets: enabling, the
// watchdog, the e-stop input and the fault reset, each checked on what reached the
// outputs, in which order and in which period.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge_test_support.h"
#include "hil/bridge/hardware_drive.h"

namespace hil::bridge::test {
namespace {

class HardwareDriveTest : public ::testing::Test {
 protected:
  BridgeConfig config_ = fakeConfig();
  FakeBackend io_{config_};
  HardwareDrive drive_{config_, io_};
  int n_ = static_cast<int>(config_.joints.size());
  uint64_t seq_ = 0;

  // One period with a command (as the realtime loop runs it: latched, then advanced).
  const DriveFeedbackFrame& run(bool enable, double volts = 0.0, bool reset = false) {
    WireError e;
    const DriveCommandFrame c = command(++seq_, n_, enable, volts, reset);
    EXPECT_TRUE(drive_.validate(c, e)) << e.message;
    drive_.accept(c);
    return drive_.advance();
  }
};

TEST_F(HardwareDriveTest, StartsInTheSafeStateAndEnablesTorqueBeforeReleasingTheBrakes) {
  EXPECT_EQ(drive_.feedback().encoder_counts[1],
            std::llround(config_.fake.start_rad[1] * config_.joints[1].gear_ratio *
                         static_cast<double>(config_.joints[1].counts_per_rev) / (2 * M_PI)))
      << "the first feedback has the encoders as they are";
  const auto start = io_.trace();
  EXPECT_EQ(safeStateAt(start, 0, n_), 0) << "the constructor writes the safe state first";
  const size_t before = start.size();
  const DriveFeedbackFrame& f = run(true, 2.0);
  const auto t = io_.trace();
  ASSERT_EQ(t.size(), before + 3 * static_cast<size_t>(n_));
  for (int j = 0; j < n_; ++j) {
    EXPECT_EQ(t[before + j].kind, FakeWrite::Kind::kEnable);
    EXPECT_EQ(t[before + n_ + j].kind, FakeWrite::Kind::kBrake);
    EXPECT_EQ(t[before + n_ + j].value, 0.0) << "released";
    EXPECT_EQ(t[before + 2 * n_ + j].kind, FakeWrite::Kind::kVoltage);
    EXPECT_EQ(t[before + 2 * n_ + j].value, 2.0);
    EXPECT_TRUE(f.status[static_cast<size_t>(j)] & status_bit::kEnabled);
    EXPECT_FALSE(f.status[static_cast<size_t>(j)] & status_bit::kBrake);
  }
  for (int k = 0; k < 50; ++k) run(true, 2.0);
  EXPECT_GT(io_.jointVelocity(0), 0.0) << "positive volts turn the joint forwards";
}

TEST_F(HardwareDriveTest, AWatchdogTripWritesTheSafeStateInThePeriodItTripsIn) {
  run(true, 1.0);
  const uint64_t enabled_in = io_.period();
  const size_t before = io_.trace().size();
  uint64_t trip_period = 0;
  for (uint32_t k = 0; k < config_.watchdog_periods + 5; ++k) {
    const DriveFeedbackFrame& f = drive_.advance();  // no command
    if (trip_period == 0 && (f.fault_word & fault_bit::kWatchdog)) trip_period = io_.period();
  }
  ASSERT_EQ(trip_period, enabled_in + config_.watchdog_periods) << "the limit's period trips it";
  EXPECT_TRUE(drive_.takeWatchdogTrip());
  // What status reports: one trip; the periods missed while the drives were on (the limit),
  // not the ones after it, when they were off.
  EXPECT_EQ(drive_.counters().watchdog_trips, 1u);
  EXPECT_EQ(drive_.counters().missed_periods, config_.watchdog_periods);
  const auto t = io_.trace();
  const long at = safeStateAt(t, before, n_);
  ASSERT_GE(at, 0);
  EXPECT_EQ(t[static_cast<size_t>(at)].period, trip_period) << "within the trip's own period";
  EXPECT_EQ(t.size(), static_cast<size_t>(at) + 3 * static_cast<size_t>(n_))
      << "nothing written after the safe state while the fault is latched";
}

TEST_F(HardwareDriveTest, AnEstopInputDisablesWithinItsPeriodAndOnlyAResetAfterReleaseReEnables) {
  run(true, 1.0);
  io_.pressEstop(true);
  const size_t before = io_.trace().size();
  const DriveFeedbackFrame& pressed = run(true, 1.0);
  const uint64_t press_period = io_.period();
  EXPECT_TRUE(pressed.fault_word & fault_bit::kEstop);
  EXPECT_TRUE(pressed.status[0] & status_bit::kEstop);
  const auto t = io_.trace();
  const long at = safeStateAt(t, before, n_);
  ASSERT_EQ(at, static_cast<long>(before)) << "the safe state is the first thing written";
  EXPECT_EQ(t[static_cast<size_t>(at)].period, press_period);

  EXPECT_TRUE(run(true, 1.0, true).fault_word & fault_bit::kEstop) << "pressed: no reset";
  io_.pressEstop(false);
  EXPECT_TRUE(run(true, 1.0).fault_word & fault_bit::kEstop) << "released, still latched";
  EXPECT_FALSE(drive_.enabled());
  EXPECT_EQ(run(true, 1.0, true).fault_word, 0u) << "a reset after the release clears it";
  EXPECT_TRUE(drive_.enabled());
}

TEST_F(HardwareDriveTest, ANewSessionTurnsTheDrivesOffAndKeepsLatchedFaults) {
  run(true, 1.0);
  io_.pressEstop(true);
  run(true, 1.0);
  io_.pressEstop(false);
  const size_t before = io_.trace().size();
  drive_.beginSession();
  EXPECT_GE(safeStateAt(io_.trace(), before, n_), 0);
  EXPECT_TRUE(drive_.handshake().fault_word & fault_bit::kEstop) << "the next controller sees it";
  EXPECT_EQ(drive_.handshake().server_kind, ServerKind::kBridge);
  EXPECT_EQ(drive_.handshake().drive_interface, "fake plant");
  EXPECT_TRUE(drive_.handshake().sensors.empty()) << "encoders only: other sensors are optional";
}

TEST_F(HardwareDriveTest,
       CommandsBeyondTheAmplifierLimitAreClampedAndFlaggedAndOldSequencesRefused) {
  const DriveFeedbackFrame& f = run(true, 11.5);
  EXPECT_TRUE(f.status[0] & status_bit::kSaturated);
  EXPECT_EQ(io_.trace().back().value, config_.joints.back().voltage_limit_v);
  WireError e;
  EXPECT_FALSE(drive_.validate(command(seq_, n_, true), e)) << "a repeated sequence number";
  EXPECT_FALSE(drive_.validate(command(seq_ + 1, n_ - 1, true), e)) << "a joint missing";
  EXPECT_EQ(e.code, ErrorCode::kWrongJointCount);
}

}  // namespace
}  // namespace hil::bridge::test
