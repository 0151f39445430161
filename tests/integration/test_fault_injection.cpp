// Fault injection on the real daemon, one test per fault category, each with the
// reaction it defines and a recording that misses no period: drive channel (the
// controller rides through; the run replays bit for bit under the same seed),
// encoders (a jump stops the controller), tracker (the DPF falls back to the
// semi-closed loop), drives (a drive fault stops the controller and stays latched until
// an explicit reset), plant (payload drop, restart), and the watchdog's reaction time.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "daemon_fixture.h"
#include "hil/v3/session.pb.h"
#include "hilctl/recording_reader.h"
#include "raw_drive_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

class Faults : public OverDriveTransports<> {
 protected:
  std::string dir() const {
    const std::string d = scratchPath("faults");
    std::filesystem::create_directories(d);
    return d;
  }
  std::vector<std::string> extraArgs() const override {
    return {"--record", dir() + "/" + name() + ".hilrec"};
  }
  // The test's name as a file name: a parameterised one's "/1" made "-1".
  static std::string name() {
    std::string n = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(n.begin(), n.end(), '/', '-');
    return n;
  }
  std::string recording() const { return dir() + "/" + name() + ".hilrec"; }
  // The schedule goes in as YAML through hilctl, as a user would.
  void schedule(const std::string& yaml) {
    const std::string file = dir() + "/" + name() + ".yaml";
    std::ofstream(file) << yaml;
    const std::string out = dir() + "/" + name() + "-hilctl.out";
    ASSERT_EQ(hilctl({"faults", file}, out), 0) << slurp(out);
  }
  // hil-controller on the short test move; returns its exit code.
  int controller(const std::string& log, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{kBin + "/hil-controller",
                                  "--drive",
                                  drive_,
                                  "--program",
                                  kSrc + "/tests/data/short_move.yaml",
                                  "--summary",
                                  dir() + "/" + name() + ".json"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return ChildProcess::start(argv, log).wait(std::chrono::minutes(2)).value_or(-1);
  }
  nlohmann::json summary() const {
    return nlohmann::json::parse(slurp(dir() + "/" + name() + ".json"));
  }
  // Every period the daemon ran is in the recording, in order, none twice.
  void expectRecordingComplete(session::SessionClient& s, uint64_t at_least = 500) {
    v3::SessionRequest snap;
    snap.mutable_telemetry_snapshot();
    const uint64_t periods = s.call(snap).telemetry_snapshot().latest().sequence();
    v3::SessionRequest stop;
    stop.mutable_stop_recording();
    s.call(stop);
    client::RecordingReader r(recording());
    v3::RecordingEntry e;
    uint64_t last = 0, count = 0;
    bool gap = false;
    while (r.next(e)) {
      if (!e.has_period()) continue;
      gap = gap || e.period().sequence() != last + 1;
      last = e.period().sequence();
      ++count;
    }
    EXPECT_FALSE(gap);
    EXPECT_FALSE(r.truncated());
    EXPECT_GE(periods, at_least);
    EXPECT_EQ(count, periods) << "frames missing from the recording";
  }
};

TEST_P(Faults, DriveChannelFaultsTheControllerRidesThroughAndTheRunReplaysBitIdentical) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  schedule(R"(seed: 42
faults:
  - {kind: channel.loss, at_s: 0.2, duration_s: 0.2, probability: 0.3}
  - {kind: channel.burst_loss, at_s: 0.4, duration_s: 0.2, p_good_to_bad: 0.05, p_bad_to_good: 0.3}
  - {kind: channel.delay, at_s: 0.6, duration_s: 0.1, periods: 2}
  - {kind: channel.jitter, at_s: 0.7, duration_s: 0.1, max_periods: 3}
  - {kind: channel.reorder, at_s: 0.8, duration_s: 0.1, probability: 0.3}
  - {kind: channel.duplicate, at_s: 0.9, duration_s: 0.1, probability: 0.5}
  - {kind: channel.feedback_delay, at_s: 0.3, duration_s: 0.02, period_s: 0.2, periods: 3, jitter_periods: 2}
)");
  const std::string log = dir() + "/" + name() + "-controller.log";
  ASSERT_EQ(controller(log), 0) << slurp(log);
  const auto st = s.status();
  EXPECT_GT(st.commands_lost, 30u);
  EXPECT_GT(st.stale_deliveries, 10u);
  EXPECT_EQ(st.watchdog_trips, 0u);
  EXPECT_GE(summary()["feedback_lag_periods"]["max"].get<int>(), 3) << "latency is visible";
  expectRecordingComplete(s);
  // Same seed, same commands: the same faults, bit for bit.
  const std::string out = dir() + "/" + name() + "-replay.out";
  ASSERT_EQ(hilctl({"replay", recording(), "--out", dir() + "/replay-" + name()}, out), 0)
      << slurp(out);
  EXPECT_NE(slurp(out).find("\"bit_identical\":true"), std::string::npos) << slurp(out);
}

// A schedule given at start (hil-emulator --faults) goes into the recording too.
class FaultsFromTheCommandLine : public Faults {
 protected:
  std::vector<std::string> extraArgs() const override {
    auto a = Faults::extraArgs();
    a.insert(a.end(), {"--faults", kSrc + "/tests/data/faults_lossy.yaml"});
    return a;
  }
};

TEST_P(FaultsFromTheCommandLine, AScheduleFromStartReplaysBitIdentical) {
  session::SessionClient s(ctx_, session_);
  EXPECT_EQ(s.status().faults_scheduled, 2u);
  s.reset();
  const std::string log = dir() + "/" + name() + "-controller.log";
  ASSERT_EQ(controller(log), 0) << slurp(log);
  EXPECT_GT(s.status().commands_lost, 50u);
  expectRecordingComplete(s);
  const std::string out = dir() + "/" + name() + "-replay.out";
  ASSERT_EQ(hilctl({"replay", recording(), "--out", dir() + "/replay-" + name()}, out), 0)
      << slurp(out);
}

TEST_P(Faults, AnEncoderJumpStopsTheControllerWithItsDrivesDisabled) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  // 5e6 counts: 0.3 rad at joint 2 in one period, far beyond any motion of the arm.
  schedule(R"(seed: 1
faults:
  - {kind: encoder.missed_counts, at_s: 0.1, duration_s: 0.2, joint: 3, fraction: 0.2}
  - {kind: encoder.stuck, at_s: 0.3, duration_s: 0.05, joint: 4}
  - {kind: encoder.jump, at_sequence: 600, joint: 2, counts: 5000000}
)");
  const std::string log = dir() + "/" + name() + "-controller.log";
  EXPECT_EQ(controller(log), 1);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("joint 2 encoder moved"), std::string::npos) << text;
  EXPECT_NE(text.find("drives disabled"), std::string::npos) << text;
  EXPECT_NE(text.find("last feedback: sequence 600"), std::string::npos) << text;
  EXPECT_FALSE(s.status().drives_enabled);
  expectRecordingComplete(s);
}

TEST_P(Faults, TrackerOcclusionAndStaleSamplesSendTheDpfToTheSemiClosedLoop) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  schedule(R"(faults:
  - {kind: tracker.occlusion, at_s: 0.3, duration_s: 0.15, tracker: 1}
  - {kind: tracker.stale, at_s: 0.7, duration_s: 0.1, tracker: 1}
  - {kind: tracker.noise, at_s: 0.9, duration_s: 0.1, std_m: 0.0002}
)");
  const std::string log = dir() + "/" + name() + "-controller.log";
  ASSERT_EQ(controller(log, {"-c", kSrc + "/configs/controller/dobdpf_tracker_dpf.yaml"}), 0)
      << slurp(log);
  // Stale 50 ms after the last good sample: about 100 + 50 cycles.
  const int stale = summary()["tracker_stale_cycles"].get<int>();
  EXPECT_GT(stale, 120);
  EXPECT_LT(stale, 200);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("tracker stale at"), std::string::npos) << text;
  EXPECT_NE(text.find("tracker back at"), std::string::npos) << text;
  expectRecordingComplete(s);
}

TEST_P(Faults, ADriveFaultStopsTheControllerAndStaysLatchedUntilAnExplicitReset) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  schedule(R"(faults:
  - {kind: drive.voltage_offset, at_s: 0.1, duration_s: 0.2, joint: 1, volts: 0.2}
  - {kind: drive.fault, at_sequence: 500, duration_s: 0.01, joint: 3}
)");
  const std::string log = dir() + "/" + name() + "-controller.log";
  EXPECT_EQ(controller(log), 1);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("fault word 2 (drive fault)"), std::string::npos) << text;
  EXPECT_EQ(s.status().fault_word, 2u) << "latched after the fault's window";
  // A new controller session does not clear it; the fault-reset bit does.
  RawDrivePeer peer(ctx_, drive_);
  ASSERT_TRUE(peer.hello("resetter"));
  DriveFeedbackFrame f;
  WireError e;
  DriveCommandFrame c;
  c.joint_count = 5;
  // Past the fault's 10 ms window (a reset while the cause lasts does not clear it).
  for (c.sequence = 1; c.sequence <= 20; ++c.sequence) {
    ASSERT_EQ(peer.step(c, f, e), EmulatorMessageKind::kFeedback);
    EXPECT_EQ(f.fault_word, fault_bit::kDriveFault);
  }
  c.fault_reset = true;
  ASSERT_EQ(peer.step(c, f, e), EmulatorMessageKind::kFeedback);
  EXPECT_EQ(f.fault_word, 0u);
  EXPECT_EQ(f.status[2] & status_bit::kFault, 0u);
  expectRecordingComplete(s);
}

TEST_P(Faults, PayloadDropAndAnEmulatorRestartEndTheLeaseWithATypedError) {
  session::SessionClient s(ctx_, session_);
  s.setPayload(2.2);
  s.reset();
  schedule(R"(faults:
  - {kind: plant.payload_drop, at_s: 0.3}
  - {kind: emulator.restart, at_sequence: 800}
)");
  const std::string log = dir() + "/" + name() + "-controller.log";
  EXPECT_EQ(controller(log), 1);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("not-connected"), std::string::npos) << text;
  EXPECT_NE(text.find("restarted"), std::string::npos) << text;
  const auto st = s.status();
  EXPECT_EQ(st.restarts, 1u);
  EXPECT_EQ(st.payload_kg, 0.0);
  EXPECT_FALSE(st.controller_connected);
  EXPECT_FALSE(st.drives_enabled);
  expectRecordingComplete(s);
  client::RecordingReader r(recording());
  v3::RecordingEntry e;
  int restarts = 0;
  while (r.next(e)) restarts += e.has_drive() && e.drive().kind() == v3::DriveEvent::KIND_RESTART;
  EXPECT_EQ(restarts, 1);
}

TEST_P(Faults, WatchdogReactsWithinItsLimitInLockstep) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  schedule(R"(faults:
  - {kind: channel.loss, at_sequence: 100, duration_s: 0.05, probability: 1.0}
)");
  RawDrivePeer peer(ctx_, drive_);
  ASSERT_TRUE(peer.hello("watchdog-test"));
  DriveFeedbackFrame f;
  WireError e;
  DriveCommandFrame c;
  c.joint_count = 5;
  c.enable = true;
  int first_lost = -1, reaction = -1;
  for (int k = 1; k <= 200 && reaction < 0; ++k) {
    c.sequence = static_cast<uint64_t>(k);
    ASSERT_EQ(peer.step(c, f, e), EmulatorMessageKind::kFeedback) << e.message;
    if (first_lost < 0 && f.sequence != c.sequence) first_lost = k;
    if (f.fault_word & fault_bit::kWatchdog) reaction = k - first_lost + 1;
  }
  ASSERT_EQ(first_lost, 100);
  const auto st = s.status();
  // watchdog_periods: 20 in the default config; the figure the note quotes.
  std::fprintf(stderr, "watchdog reaction: %d periods (limit 20)\n", reaction);
  EXPECT_GE(reaction, 1);
  EXPECT_LE(reaction, 21);
  EXPECT_EQ(st.watchdog_trips, 1u);
  EXPECT_LT(st.command_success_rate, 0.85);
  EXPECT_FALSE(st.controller_connected) << "a tripped watchdog ends the lease";
  expectRecordingComplete(s, 100);
}

// The latched watchdog survives a new session: the next controller is told in the
// handshake, its enable commands leave the drives off, and only fault_reset clears it.
TEST_P(Faults, ANewControllerAfterAWatchdogTripMustResetTheFault) {
  session::SessionClient s(ctx_, session_);
  s.reset();
  schedule(R"(faults:
  - {kind: channel.loss, at_sequence: 50, duration_s: 0.03, probability: 1.0}
)");
  {
    RawDrivePeer first(ctx_, drive_);
    ASSERT_TRUE(first.hello("tripper"));
    DriveFeedbackFrame f;
    WireError e;
    DriveCommandFrame c;
    c.joint_count = 5;
    c.enable = true;
    for (c.sequence = 1; c.sequence <= 100 && !(f.fault_word & fault_bit::kWatchdog);
         ++c.sequence) {
      ASSERT_EQ(first.step(c, f, e), EmulatorMessageKind::kFeedback) << e.message;
    }
    ASSERT_NE(f.fault_word & fault_bit::kWatchdog, 0u);
  }
  ASSERT_FALSE(s.status().controller_connected);
  // A controller that does not reset is refused with the reason, drives off.
  const std::string log = dir() + "/" + name() + "-controller.log";
  EXPECT_EQ(controller(log), 1);
  EXPECT_NE(slurp(log).find("latched faults: fault word 1 (watchdog)"), std::string::npos)
      << slurp(log);
  EXPECT_NE(slurp(log).find("--fault-reset"), std::string::npos);
  RawDrivePeer next(ctx_, drive_);
  HandshakeInfo hs;
  ASSERT_TRUE(next.hello("next", &hs));
  EXPECT_EQ(hs.fault_word, fault_bit::kWatchdog);
  DriveFeedbackFrame f;
  WireError e;
  DriveCommandFrame c;
  c.joint_count = 5;
  c.enable = true;
  for (c.sequence = 1; c.sequence <= 30; ++c.sequence) {
    ASSERT_EQ(next.step(c, f, e), EmulatorMessageKind::kFeedback) << e.message;
    EXPECT_EQ(f.fault_word, fault_bit::kWatchdog);
    EXPECT_EQ(f.status[0] & status_bit::kEnabled, 0u) << "enabled without fault_reset";
  }
  EXPECT_TRUE(s.status().controller_connected) << "the latched fault does not end the lease";
  EXPECT_FALSE(s.status().drives_enabled);
  next.goodbye();
  // Asked to, hil-controller clears it and runs its program.
  EXPECT_EQ(controller(log, {"--fault-reset"}), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("cleared by a fault reset"), std::string::npos) << slurp(log);
  EXPECT_EQ(s.status().fault_word, 0u);
}

INSTANTIATE_TEST_SUITE_P(Transports, Faults, ::testing::ValuesIn(kDriveTransports));
INSTANTIATE_TEST_SUITE_P(Transports, FaultsFromTheCommandLine,
                         ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test

namespace hil::test {
namespace {

// A schedule loaded late (the emulated time is past its faults) says so, and how to
// re-arm it; one whose faults lie ahead says nothing of the kind.
TEST_P(Faults, AScheduleWhoseFaultsLieInThePastIsWarnedWithHowToReArmIt) {
  ASSERT_EQ(controller(dir() + "/" + name() + "-controller.log"), 0);  // ~1.3 s emulated
  const std::string file = dir() + "/" + name() + ".yaml";
  std::ofstream(file)
      << "faults:\n"
         "  - {kind: channel.loss, at_s: 0.1, duration_s: 0.2, probability: 0.5}\n"
         "  - {kind: drive.fault, at_s: 0.5, joint: 1}\n"
         "  - {kind: channel.loss, at_s: 1000, duration_s: 0.2, probability: 0.5}\n";
  const std::string out = dir() + "/" + name() + "-hilctl.out";
  ASSERT_EQ(hilctl({"faults", file}, out), 0) << slurp(out);
  const std::string text = slurp(out);
  EXPECT_NE(text.find("2 of the 3 faults lie before the emulated time"), std::string::npos) << text;
  EXPECT_NE(text.find("hilctl reset"), std::string::npos) << text;
  const auto json = nlohmann::json::parse(text.substr(text.find('{')));
  EXPECT_EQ(json.at("in_the_past"), 2);
  EXPECT_EQ(json.at("scheduled"), 3);
  // After a reset the time starts at 0: nothing in the past.
  ASSERT_EQ(hilctl({"reset"}, out), 0) << slurp(out);
  ASSERT_EQ(hilctl({"faults", file}, out), 0) << slurp(out);
  EXPECT_EQ(slurp(out).find("warning"), std::string::npos) << slurp(out);
}

}  // namespace
}  // namespace hil::test
