// The same controller binary in realtime mode; the drive watchdog on a real daemon; the
// controller's reaction when its feedback stops.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "daemon_fixture.h"
#include "hil/v3/session.pb.h"
#include "hil/wire/drive_codec.h"
#include "raw_drive_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

class RealtimeDaemon : public OverDriveTransports<> {
 protected:
  std::vector<std::string> extraArgs() const override { return {"--timing", "realtime"}; }

  // Feedback without commands until the watchdog bit shows (at most 200 periods): the step
  // that first reported sequence `last` and the step of the trip, torque off and brakes on.
  static void awaitTrip(RawDrivePeer& peer, uint64_t last, uint64_t& applied_step,
                        uint64_t& tripped_step) {
    DriveFeedbackFrame f;
    HandshakeInfo h;
    WireError e;
    for (int k = 0; k < 200 && tripped_step == 0; ++k) {
      ASSERT_EQ(peer.receive(f, e, h), EmulatorMessageKind::kFeedback);
      const uint64_t step = static_cast<uint64_t>(f.drive_time_ns / 1'000'000);
      // The period that latched the last command is the first to report its sequence.
      if (f.sequence == last && applied_step == 0) applied_step = step;
      if (f.status[0] & status_bit::kWatchdog) {
        tripped_step = step;
        for (int j = 0; j < 5; ++j) {
          EXPECT_EQ(f.status[static_cast<size_t>(j)] & status_bit::kEnabled, 0u);
          EXPECT_NE(f.status[static_cast<size_t>(j)] & status_bit::kBrake, 0u);
        }
      }
    }
  }
};

// This machine stalls a process for 20 ms now and then (no RT kernel); the controller
// run is about running unchanged in realtime, not about the watchdog, so it gets a
// watchdog that such a stall does not trip.
class RealtimeDaemonLenientWatchdog : public OverDriveTransports<> {
 protected:
  std::vector<std::string> extraArgs() const override {
    return {"--timing", "realtime", "--watchdog-periods", "2000"};
  }
};

TEST_P(RealtimeDaemonLenientWatchdog, TheControllerRunsUnchangedAgainstARealtimeDaemon) {
  const std::string log = scratchPath("rt-controller.log");
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kData + "/short_move.yaml", "--name", "rt-test"},
                               log);
  EXPECT_EQ(c.wait(std::chrono::seconds(30)).value_or(-1), 0) << slurp(log);
  session::SessionClient session(ctx_, session_);
  const auto s = session.status();
  EXPECT_EQ(s.timing_mode, TimingMode::kRealtime);
  // About 1 s of program at 1 kHz: one command per feedback it read. Realtime periods run
  // whether or not a command came, so there are at least as many periods.
  EXPECT_GT(s.commands_applied, 500u);
  EXPECT_GE(s.step, s.commands_applied);
  EXPECT_EQ(s.commands_rejected, 0u);
  EXPECT_FALSE(s.controller_connected) << "the lease ends with the controller's goodbye";
}

// Realtime latency emulation: 2 periods of sensor latency and 1 of command latency with
// 1 of jitter show in the controller's own loop figure (feedback lag in sequence numbers).
// (7.5 periods made the conventional loop's 15 Hz velocity loop ring into saturation on
// a loaded CI machine: 40 degrees of phase. The latency is real; the gains are not for it.)
TEST_P(RealtimeDaemonLenientWatchdog, EmulatedLatencyShowsInTheControllersLoopFigures) {
  const std::string base = scratchPath("rt-latency");
  auto lag = [&](const std::string& tag) {
    auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                  kData + "/short_move.yaml", "--summary", base + tag + ".json"},
                                 base + tag + ".log");
    EXPECT_EQ(c.wait(std::chrono::seconds(30)).value_or(-1), 0) << slurp(base + tag + ".log");
    return nlohmann::json::parse(slurp(base + tag + ".json"))["feedback_lag_periods"];
  };
  session::SessionClient session(ctx_, session_);
  const auto clean = lag("-clean");
  v3::SessionRequest req;
  auto* s = req.mutable_set_fault_schedule();
  for (const auto& [kind, params] :
       std::vector<std::pair<std::string, std::map<std::string, double>>>{
           {"channel.feedback_delay", {{"periods", 2}}},
           {"channel.delay", {{"periods", 1}}},
           {"channel.jitter", {{"max_periods", 1}}}}) {
    auto* f = s->add_faults();
    f->set_kind(kind);
    f->set_duration_s(1e5);  // from now on
    for (const auto& [k, v] : params) (*f->mutable_parameters())[k] = v;
  }
  session.call(req);
  const auto late = lag("-late");
  const double added = late["mean"].get<double>() - clean["mean"].get<double>();
  std::fprintf(stderr, "feedback lag: %.2f periods clean, %.2f with 3.5 periods emulated\n",
               clean["mean"].get<double>(), late["mean"].get<double>());
  // Reordered commands the drives drop pull the mean below 3.5; a busy machine adds some.
  EXPECT_GT(added, 2.0);
  EXPECT_LT(added, 5.0);
  EXPECT_GE(late["max"].get<int>(), 4);
}

// Ctrl-C in realtime: the controller, not the watchdog (20 s here), turns the drives off,
// and its Goodbye ends the lease at once.
INSTANTIATE_TEST_SUITE_P(Transports, RealtimeDaemonLenientWatchdog,
                         ::testing::ValuesIn(kDriveTransports));

class RealtimeDaemonSlowWatchdog : public OverDriveTransports<> {
 protected:
  std::vector<std::string> extraArgs() const override {
    return {"--timing", "realtime", "--watchdog-periods", "20000"};
  }
};

TEST_P(RealtimeDaemonSlowWatchdog, SigintTurnsTheDrivesOffBeforeTheWatchdogWould) {
  const std::string base = scratchPath("rt-sigint");
  std::ofstream(base + ".yaml") << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                                   "    - {type: dwell, duration_s: 60}\n";
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                base + ".yaml", "--log", base + ".csv"},
                               base + ".log");
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(5000));
  bool running = false;
  for (int i = 0; i < 6000 && !running; ++i) {
    running = session.status().commands_applied > 1500;  // more than a second: rows on disk
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(running) << slurp(base + ".log");
  c.signal(SIGINT);
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 130) << slurp(base + ".log");
  const auto s = session.status();
  EXPECT_FALSE(s.drives_enabled);
  EXPECT_FALSE(s.controller_connected);
  EXPECT_EQ(s.watchdog_trips, 0u) << "the watchdog did the controller's job";
  std::ifstream csv(base + ".csv");
  size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GT(rows, 1000u) << "the log so far is written";
}

TEST_P(RealtimeDaemon, WatchdogRemovesTorqueWhenCommandsStop) {
  RawDrivePeer peer(ctx_, drive_);
  DriveFeedbackFrame f;
  HandshakeInfo h;
  WireError e;
  auto next = [&] { return peer.receive(f, e, h); };
  // A stall of the test itself for 20 ms during the enable phase trips the watchdog
  // early; then the attempt is repeated with a new session (the stall is counted, not
  // forbidden).
  for (int attempt = 0; attempt < 3; ++attempt) {
    HelloInfo hello;
    hello.client_name = "stalling";
    peer.send(peer.codec_.encodeHello(hello));
    EmulatorMessageKind kind;
    while ((kind = next()) == EmulatorMessageKind::kFeedback) {
    }
    ASSERT_EQ(kind, EmulatorMessageKind::kHandshake);
    DriveCommandFrame cmd;
    cmd.joint_count = 5;
    cmd.enable = true;
    const uint64_t last = 50;
    bool stalled = false;
    for (uint64_t k = 1; k <= last && !stalled; ++k) {
      ASSERT_EQ(next(), EmulatorMessageKind::kFeedback);
      // Once a command of this attempt is followed (the first resets any earlier trip).
      stalled = f.sequence >= 1 && (f.status[0] & status_bit::kWatchdog) != 0;
      cmd.sequence = k;
      cmd.fault_reset = k == 1;  // a trip of an earlier attempt stays latched until reset
      peer.send(peer.codec_.encodeCommand(cmd));
    }
    if (stalled) continue;
    // Stop commanding; count the feedback periods until the watchdog bit shows.
    const uint64_t skipped = peer.skipped();
    uint64_t applied_step = 0, tripped_step = 0;
    ASSERT_NO_FATAL_FAILURE(awaitTrip(peer, last, applied_step, tripped_step));
    ASSERT_GT(tripped_step, 0u) << "the watchdog never tripped";
    // Over shm:// a stalled reader misses feedback (the ring keeps the newest): a stall too.
    if (peer.skipped() != skipped) continue;
    // watchdog_periods = 20 in the default config: torque off in the 20th period without
    // a command after the one that applied the last.
    ASSERT_GT(applied_step, 0u);
    EXPECT_GE(tripped_step - applied_step, 19u);
    EXPECT_LE(tripped_step - applied_step, 21u);
    session::SessionClient session(ctx_, session_);
    EXPECT_GE(session.status().watchdog_trips, 1u);
    EXPECT_FALSE(session.status().controller_connected) << "a tripped watchdog ends the lease";
    return;
  }
  FAIL() << "the test peer stalled for 20 ms in every attempt";
}

class LostDaemon : public OverDriveTransports<> {};

TEST_P(LostDaemon, ControllerDisablesAndExitsWhenItsFeedbackStops) {
  const std::string log = scratchPath("lost-controller.log");
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                std::string(HIL_SOURCE_DIR) + "/configs/experiments/circle.yaml"},
                               log);
  // Let it run, then kill the daemon outright.
  session::SessionClient session(ctx_, session_);
  for (int i = 0; i < 100 && session.status().commands_applied < 500; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  daemon_.signal(SIGKILL);
  daemon_.wait(std::chrono::seconds(5));
  const auto code = c.wait(std::chrono::seconds(10));
  ASSERT_TRUE(code.has_value()) << "the controller hangs without feedback";
  EXPECT_EQ(*code, 1);
  // Over ZeroMQ the feedback timeout says so; over shm:// the socket's end of file, at once.
  EXPECT_NE(slurp(log).find(shmDrive() ? "closed the connection" : "feedback lost"),
            std::string::npos)
      << slurp(log);
  daemon_ = ChildProcess();  // already gone: nothing to stop in TearDown
}

INSTANTIATE_TEST_SUITE_P(Transports, RealtimeDaemon, ::testing::ValuesIn(kDriveTransports));
INSTANTIATE_TEST_SUITE_P(Transports, RealtimeDaemonSlowWatchdog,
                         ::testing::ValuesIn(kDriveTransports));
INSTANTIATE_TEST_SUITE_P(Transports, LostDaemon, ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
