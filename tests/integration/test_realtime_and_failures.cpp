// The same controller binary in realtime mode; the drive watchdog on a real daemon; the
// controller's reaction when its feedback stops.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include "daemon_fixture.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class RealtimeDaemon : public DaemonFixture {
 protected:
  std::vector<std::string> extraArgs() const override { return {"--timing", "realtime"}; }
};

TEST_F(RealtimeDaemon, TheControllerRunsUnchangedAgainstARealtimeDaemon) {
  const std::string log = "/tmp/hil-test-" + std::to_string(getpid()) + "-rt-controller.log";
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kData + "/short_move.yaml", "--name", "rt-test"},
                               log);
  EXPECT_EQ(c.wait(std::chrono::seconds(30)).value_or(-1), 0) << slurp(log);
  net::SessionClient session(ctx_, session_);
  const auto s = session.status();
  EXPECT_EQ(s.timing_mode(), v1::TIMING_MODE_REALTIME);
  // About 1 s of program at 1 kHz; realtime periods run whether or not a command came.
  EXPECT_GT(s.commands_applied(), 900u);
  EXPECT_GE(s.step(), s.commands_applied());
  EXPECT_EQ(s.commands_rejected(), 0u);
  EXPECT_FALSE(s.controller_connected()) << "the lease ends with the controller's goodbye";
}

TEST_F(RealtimeDaemon, WatchdogRemovesTorqueWhenCommandsStop) {
  zmq::socket_t s = net::makeSocket(ctx_, zmq::socket_type::dealer, net::driveLimits());
  s.connect(drive_);
  DriveCodec codec;
  HelloInfo hello;
  hello.client_name = "stalling";
  auto bytes = codec.encodeHello(hello);
  s.send(zmq::buffer(bytes.data(), bytes.size()));
  s.set(zmq::sockopt::rcvtimeo, 2000);
  DriveFeedbackFrame f;
  HandshakeInfo h;
  WireError e;
  zmq::message_t m;
  ASSERT_TRUE(s.recv(m));
  ASSERT_EQ(codec.decodeEmulatorMessage(m.data(), m.size(), f, h, e),
            EmulatorMessageKind::kHandshake);
  // Enable with zero volts for a while, answering every feedback.
  DriveCommandFrame cmd;
  cmd.joint_count = 5;
  cmd.enable = true;
  for (int k = 1; k <= 200; ++k) {
    ASSERT_TRUE(s.recv(m));
    cmd.sequence = static_cast<uint64_t>(k);
    bytes = codec.encodeCommand(cmd);
    s.send(zmq::buffer(bytes.data(), bytes.size()));
  }
  // Then stop commanding and count the feedback periods until the watchdog bit shows.
  uint64_t applied_step = 0, tripped_step = 0;
  for (int k = 0; k < 200 && tripped_step == 0; ++k) {
    ASSERT_TRUE(s.recv(m));
    ASSERT_EQ(codec.decodeEmulatorMessage(m.data(), m.size(), f, h, e),
              EmulatorMessageKind::kFeedback);
    const uint64_t step = static_cast<uint64_t>(f.emulator_time_ns / 1'000'000);
    // The period that latched the last command is the first to report its sequence.
    if (f.sequence == 200 && applied_step == 0) applied_step = step;
    if (f.status[0] & status_bit::kWatchdog) {
      tripped_step = step;
      for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(f.status[static_cast<size_t>(j)] & status_bit::kEnabled, 0u);
        EXPECT_NE(f.status[static_cast<size_t>(j)] & status_bit::kBrake, 0u);
      }
    }
  }
  ASSERT_GT(tripped_step, 0u) << "the watchdog never tripped";
  // watchdog_periods = 20 in the default config: torque off in the 20th period without a
  // command after the one that applied the last.
  ASSERT_GT(applied_step, 0u);
  EXPECT_GE(tripped_step - applied_step, 19u);
  EXPECT_LE(tripped_step - applied_step, 21u);
  net::SessionClient session(ctx_, session_);
  EXPECT_EQ(session.status().watchdog_trips(), 1u);
}

TEST_F(DaemonFixture, ControllerDisablesAndExitsWhenItsFeedbackStops) {
  const std::string log = "/tmp/hil-test-" + std::to_string(getpid()) + "-lost-controller.log";
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                std::string(HIL_SOURCE_DIR) + "/configs/experiments/circle.yaml"},
                               log);
  // Let it run, then kill the daemon outright.
  net::SessionClient session(ctx_, session_);
  for (int i = 0; i < 100 && session.status().commands_applied() < 500; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  daemon_.signal(SIGKILL);
  daemon_.wait(std::chrono::seconds(5));
  const auto code = c.wait(std::chrono::seconds(10));
  ASSERT_TRUE(code.has_value()) << "the controller hangs without feedback";
  EXPECT_EQ(*code, 1);
  EXPECT_NE(slurp(log).find("feedback lost"), std::string::npos) << slurp(log);
  daemon_ = ChildProcess();  // already gone: nothing to stop in TearDown
}

}  // namespace
}  // namespace hil::test
