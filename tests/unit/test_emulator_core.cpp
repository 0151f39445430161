// The emulated drive interface without sockets: command validation, lockstep
// determinism, drives off without enable, watchdog, reset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"

namespace hil::emu {
namespace {

EmulatorConfig config() {
  return loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
}

DriveCommandFrame command(uint64_t seq, double v, bool enable = true) {
  DriveCommandFrame c;
  c.sequence = seq;
  c.enable = enable;
  c.joint_count = 5;
  for (int i = 0; i < 5; ++i)
    c.voltage[static_cast<size_t>(i)] = v * std::sin(0.001 * static_cast<double>(seq) * (i + 1));
  return c;
}

TEST(EmulatorCore, RejectsBadCommandsWithTypedErrors) {
  EmulatorCore core(config());
  WireError e;
  DriveCommandFrame c = command(1, 1.0);
  EXPECT_TRUE(core.validate(c, e));

  DriveCommandFrame wrong = c;
  wrong.joint_count = 4;
  EXPECT_FALSE(core.validate(wrong, e));
  EXPECT_EQ(e.code, ErrorCode::kWrongJointCount);

  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    DriveCommandFrame nan = c;
    nan.voltage[2] = bad;
    EXPECT_FALSE(core.validate(nan, e));
    EXPECT_EQ(e.code, ErrorCode::kNotFinite);
  }
  DriveCommandFrame big = c;
  big.voltage[0] = 50.0;
  EXPECT_FALSE(core.validate(big, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);

  core.accept(c);
  core.advance();
  EXPECT_FALSE(core.validate(c, e));  // the same sequence again
  EXPECT_EQ(e.code, ErrorCode::kStaleSequence);
}

TEST(EmulatorCore, LockstepIsBitReproducible) {
  auto run = [](EmulatorCore& core) {
    std::vector<DriveFeedbackFrame> out;
    for (uint64_t k = 1; k <= 1500; ++k) {
      core.accept(command(k, 2.0));
      out.push_back(core.advance());
    }
    return out;
  };
  EmulatorCore a(config()), b(config());
  WireError e;
  ASSERT_TRUE(b.setPayload(2.2, e) && b.setPayload(0.0, e)) << e.message;
  const auto fa = run(a), fb = run(b);
  a.reset({});
  const auto fa2 = run(a);  // the same world, reused after a reset
  ASSERT_EQ(fa.size(), fb.size());
  for (size_t k = 0; k < fa.size(); ++k) {
    ASSERT_EQ(fa[k].encoder_counts, fb[k].encoder_counts) << "period " << k;
    ASSERT_EQ(fa[k].encoder_counts, fa2[k].encoder_counts) << "period " << k;
    ASSERT_EQ(fa[k].sensors[0].values, fb[k].sensors[0].values) << "period " << k;
    ASSERT_EQ(fa[k].status, fb[k].status);
  }
  EXPECT_TRUE(a.state() == b.state());
  // The arm did move: the test would be vacuous otherwise.
  EXPECT_NE(fa.front().encoder_counts, fa.back().encoder_counts);
}

TEST(EmulatorCore, DisabledDrivesHoldTheBrakesAndIgnoreTheVoltage) {
  EmulatorCore core(config());
  const auto start = core.feedback().encoder_counts;
  for (uint64_t k = 1; k <= 200; ++k) {
    core.accept(command(k, 9.0, /*enable=*/false));
    const auto& f = core.advance();
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(f.status[static_cast<size_t>(i)] & status_bit::kEnabled, 0u);
      EXPECT_NE(f.status[static_cast<size_t>(i)] & status_bit::kBrake, 0u);
    }
  }
  EXPECT_EQ(core.feedback().encoder_counts, start);
}

TEST(EmulatorCore, WatchdogRemovesTorqueAfterTheConfiguredRejectedPeriods) {
  EmulatorConfig cfg = config();
  cfg.watchdog_periods = 5;
  EmulatorCore core(cfg);
  core.accept(command(1, 0.0));
  core.advance();
  ASSERT_TRUE(core.drivesEnabled());
  for (uint32_t i = 0; i < 4; ++i) core.countRejected();
  core.accept(command(2, 0.0));
  core.advance();
  EXPECT_TRUE(core.drivesEnabled()) << "4 rejected periods are below the limit of 5";
  for (uint32_t i = 0; i < 5; ++i) core.countRejected();
  core.accept(command(3, 0.0));
  const auto& f = core.advance();
  EXPECT_FALSE(core.drivesEnabled());
  EXPECT_NE(f.status[0] & status_bit::kWatchdog, 0u);
  EXPECT_EQ(core.counters().watchdog_trips, 1u);
  // Commands again: the fault stays latched.
  core.accept(command(4, 0.0));
  core.advance();
  EXPECT_FALSE(core.drivesEnabled());
  // A new controller session does not clear it either; its handshake says so.
  core.beginSession();
  EXPECT_EQ(core.handshake().fault_word, fault_bit::kWatchdog);
  for (uint64_t k = 1; k <= 3; ++k) {
    core.accept(command(k, 0.0));
    EXPECT_EQ(core.advance().fault_word, fault_bit::kWatchdog);
    EXPECT_FALSE(core.drivesEnabled()) << "enable without fault_reset after a trip";
  }
  // The fault-reset bit does.
  DriveCommandFrame reset = command(4, 0.0);
  reset.fault_reset = true;
  core.accept(reset);
  EXPECT_EQ(core.advance().fault_word, 0u);
  EXPECT_TRUE(core.drivesEnabled());
  EXPECT_EQ(core.handshake().fault_word, 0u);
}

TEST(EmulatorCore, ResetReturnsToHomeAtRestAndChecksItsArgument) {
  EmulatorCore core(config());
  for (uint64_t k = 1; k <= 300; ++k) {
    core.accept(command(k, 3.0));
    core.advance();
  }
  WireError e;
  EXPECT_FALSE(core.validateJointPositions({0.0, 0.0}, e));
  EXPECT_EQ(e.code, ErrorCode::kWrongJointCount);
  EXPECT_FALSE(core.validateJointPositions({0.0, 9.0, 0.0, 0.0, 0.0}, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
  core.reset({});
  EXPECT_EQ(core.state().step, 0u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(core.state().q[static_cast<size_t>(i)],
                     core.config().plant.home[static_cast<size_t>(i)]);
    EXPECT_EQ(core.state().qd[static_cast<size_t>(i)], 0.0);
  }
}

}  // namespace
}  // namespace hil::emu
