// A stop signal mid-run, as an operator's Ctrl-C or a supervisor's SIGTERM: the
// controller disables the drives, ends the lease and keeps its log; hilctl passes the
// signal on to what it started. Real processes over real sockets; no wall-clock bounds
// (every wait polls with a generous timeout).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/net/ipc_socket_files.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

size_t lineCount(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// Over both drive transports: ZeroMQ ipc and the co-located fast path.
class Interruption : public OverDriveTransports<> {
 protected:
  std::string dir() {
    const std::string d = scratchPath("interruption");
    std::filesystem::create_directories(d);
    return d;
  }
  // A program that holds for 200 emulated seconds: still running when signalled (about
  // 30 s of lockstep), and planned quickly on a loaded host (the controller plans the
  // whole program before it enables the drives).
  std::string longHold() {
    const std::string path = dir() + "/long_hold.yaml";
    std::ofstream(path) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                           "    - {type: dwell, duration_s: 200}\n";
    return path;
  }
  ChildProcess controller(const std::string& program, const std::string& stem,
                          const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{kBin + "/hil-controller", "--drive", drive_, "--program",
                                  program};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return ChildProcess::start(argv, stem + ".log");
  }
};

TEST_P(Interruption, SigintMidRunDisablesTheDrivesEndsTheLeaseAndKeepsTheStreamedLog) {
  const std::string stem = dir() + "/sigint";
  ChildProcess c =
      controller(longHold(), stem, {"--log", stem + ".csv", "--summary", stem + ".json"});
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  // Under way, and its log on disk while it runs (streamed, not kept to the end).
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 3000; })) << slurp(log_);
  ASSERT_TRUE(pollUntil([&] { return lineCount(stem + ".csv") > 1000; }))
      << "no rows in the log while the run goes on";
  ASSERT_TRUE(s.status().drives_enabled);
  c.signal(SIGINT);
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 130) << slurp(stem + ".log");
  const DaemonStatus after = s.status();
  EXPECT_FALSE(after.drives_enabled);
  EXPECT_FALSE(after.controller_connected) << "lockstep: only a Goodbye ends this lease";
  EXPECT_EQ(after.watchdog_trips, 0u);
  const std::string err = slurp(stem + ".log");
  EXPECT_NE(err.find("stopped by SIGINT"), std::string::npos) << err;
  EXPECT_EQ(err.find("drives disabled:"), std::string::npos) << "not a failure: " << err;
  // The summary and the log agree on the cycles run, fewer than planned.
  const auto summary = nlohmann::json::parse(slurp(stem + ".json"));
  EXPECT_LT(summary.at("cycles").get<size_t>(), summary.at("planned_cycles").get<size_t>());
  EXPECT_EQ(lineCount(stem + ".csv"), summary.at("cycles").get<size_t>() + 1);
  const std::string csv = slurp(stem + ".csv");
  EXPECT_EQ(csv.back(), '\n') << "the last row is whole";
  // The next controller gets the drives at once.
  ChildProcess next = controller(kData + "/short_move.yaml", stem + "-next");
  EXPECT_EQ(next.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(stem + "-next.log");
}

TEST_P(Interruption, SigtermMidRunExits143WithTheDrivesOff) {
  const std::string stem = dir() + "/sigterm";
  ChildProcess c = controller(longHold(), stem, {"--log", stem + ".csv"});
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 1000; })) << slurp(log_);
  c.signal(SIGTERM);
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 143) << slurp(stem + ".log");
  const DaemonStatus after = s.status();
  EXPECT_FALSE(after.drives_enabled);
  EXPECT_FALSE(after.controller_connected);
  EXPECT_GT(lineCount(stem + ".csv"), 1000u);
}

TEST_P(Interruption, ALeaseHeldRefusalSaysWhenTheLeaseFreesAndNamesTheHolder) {
  const std::string stem = dir() + "/lease";
  ChildProcess holder = controller(longHold(), stem + "-holder");
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 100; })) << slurp(log_);
  const std::string name = s.status().controller_name;
  // The default name tells controllers apart: program, host and pid.
  EXPECT_NE(name.find("hil-controller@"), std::string::npos) << name;
  EXPECT_NE(name.find(":" + std::to_string(holder.pid())), std::string::npos) << name;
  ChildProcess second = controller(kData + "/short_move.yaml", stem + "-second");
  EXPECT_EQ(second.wait(std::chrono::minutes(2)).value_or(-1), 1);
  const std::string err = slurp(stem + "-second.log");
  EXPECT_NE(err.find("lease-held"), std::string::npos) << err;
  EXPECT_NE(err.find(name), std::string::npos) << err;
  EXPECT_NE(err.find("frees at that controller's Goodbye"), std::string::npos) << err;
  holder.signal(SIGINT);
  EXPECT_EQ(holder.wait(std::chrono::minutes(2)).value_or(-1), 130);
}

TEST_P(Interruption, ATargetOutOfReachIsRefusedBeforeTheHello) {
  const std::string stem = dir() + "/unreachable";
  const std::string program = dir() + "/unreachable.yaml";
  std::ofstream(program) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                            "    - {type: linear, to_mm: [5000, 0, 100], feed_mm_s: 50}\n";
  ChildProcess bad = controller(program, stem);
  EXPECT_EQ(bad.wait(std::chrono::minutes(2)).value_or(-1), 1);
  const std::string err = slurp(stem + ".log");
  EXPECT_NE(err.find("(5000.0, 0.0, 100.0) mm"), std::string::npos) << "the point asked: " << err;
  EXPECT_NE(err.find("reaches"), std::string::npos) << "the limit: " << err;
  EXPECT_NE(err.find("pre-flight"), std::string::npos) << err;
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  EXPECT_FALSE(s.status().controller_connected);
  ChildProcess next = controller(kData + "/short_move.yaml", stem + "-next");
  EXPECT_EQ(next.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(stem + "-next.log");
}

// A program that fails only once the arm's pose is known (after the handshake) still
// ends the lease with a Goodbye: the next controller is not refused as lease-held.
TEST_P(Interruption, AProgramRefusedAfterTheHandshakeEndsTheLeaseAtOnce) {
  const std::string stem = dir() + "/off-circle";
  const std::string program = dir() + "/off_circle.yaml";
  std::ofstream(program) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                            "    - {type: circle, center_mm: [0, 0, 100], radius_mm: 10, "
                            "feed_mm_s: 50}\n";
  ChildProcess bad = controller(program, stem);
  EXPECT_EQ(bad.wait(std::chrono::minutes(2)).value_or(-1), 1);
  EXPECT_NE(slurp(stem + ".log").find("must start on it"), std::string::npos)
      << slurp(stem + ".log");
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  EXPECT_FALSE(s.status().controller_connected) << "the Goodbye ended the lease";
  ChildProcess next = controller(kData + "/short_move.yaml", stem + "-next");
  EXPECT_EQ(next.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(stem + "-next.log");
}

// `kill -INT` of hilctl alone (not its process group): it passes the signal on to its
// private daemon and its controller and waits for them; nothing is left listening.
// Each of a process's threads by id, with its blocked signals (SigBlk in /proc: bit n-1
// is signal n).
std::map<std::string, uint64_t> blockedSignals(pid_t pid) {
  std::map<std::string, uint64_t> out;
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& t : std::filesystem::directory_iterator(tasks)) {
    std::ifstream in(t.path() / "status");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("SigBlk:", 0) == 0) {
        out[t.path().filename().string()] = std::stoull(line.substr(7), nullptr, 16);
      }
    }
  }
  return out;
}

// A stop signal delivered to a serving thread ends its poll or epoll wait with EINTR,
// which libzmq reports as an error of the call: the daemon then exited 2 ("Interrupted
// system call") instead of stopping. All threads block them but the one in sigwait
// (which the kernel shows unblocked while it waits), and that one is not the loop.
TEST_P(Interruption, NoThreadOfTheDaemonIsInterruptedByAStopSignal) {
  ChildProcess c = controller(longHold(), dir() + "/mask");
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 100; })) << slurp(log_);
  const uint64_t stops = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
  const auto masks = blockedSignals(daemon_.pid());
  EXPECT_GE(masks.size(), 4u) << "the loop, the signals', the session's and libzmq's threads";
  std::vector<std::string> open;
  for (const auto& [tid, mask] : masks) {
    if ((mask & stops) != stops) open.push_back(tid);
  }
  ASSERT_EQ(open.size(), 1u) << "threads a stop signal can interrupt: "
                             << ::testing::PrintToString(open);
  EXPECT_NE(open[0], std::to_string(daemon_.pid())) << "the loop's thread takes the signals";
  c.signal(SIGINT);
  EXPECT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 130);
}

INSTANTIATE_TEST_SUITE_P(Transports, Interruption, ::testing::ValuesIn(kDriveTransports));

TEST(HilctlInterruption, SigintToAnExperimentStopsItsPrivateDaemonAndController) {
  const std::string d = scratchPath("hilctl-sigint");
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  // The circle experiment with a long dwell after the circle: still running when signalled.
  const std::string src = HIL_SOURCE_DIR;
  const std::string experiment = d + "/long_circle.yaml";
  std::ofstream(experiment)
      << "emulator_config: " << src << "/configs/emulator/dobdpf.yaml\n"
      << "controllers:\n  conventional: " << src << "/configs/controller/dobdpf_conventional.yaml\n"
      << "cases:\n  - {controller: conventional, payload_kg: 0.0}\n"
         "paper:\n  - {controller: conventional, payload_kg: 0.0, peak: 1.80, rms: 0.59, "
         "std: 0.31}\n"
         "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
         "    - {type: dwell, duration_s: 0.3}\n"
         "    - {type: linear, to_mm: [500, 0, 200], feed_mm_s: 50}\n"
         "    - {type: circle, center_mm: [400, 0, 200], radius_mm: 100, feed_mm_s: 50, "
         "tag: contour}\n"
         "    - {type: dwell, duration_s: 200}\n";
  ChildProcess h = ChildProcess::start(
      {kBin + "/hilctl", "experiment", "circle", "--file", experiment, "--out", d, "--no-plot"},
      d + "/hilctl.out");
  auto aControllerLogHasRows = [&] {
    for (const auto& f : std::filesystem::directory_iterator(d)) {
      if (f.path().extension() == ".csv" && lineCount(f.path().string()) > 3000) return true;
    }
    return false;
  };
  ASSERT_TRUE(pollUntil(aControllerLogHasRows)) << slurp(d + "/hilctl.out");
  h.signal(SIGINT);
  ASSERT_EQ(h.wait(std::chrono::minutes(2)).value_or(-1), 130) << slurp(d + "/hilctl.out");
  const std::string base =
      (std::filesystem::temp_directory_path() / ("hilctl-" + std::to_string(h.pid()) + "-1-"))
          .string();
  for (const char* e : {"drive", "session", "telemetry"}) {
    EXPECT_EQ(net::unixSocketListener(base + e), -1) << base << e << " still answers";
    EXPECT_FALSE(std::filesystem::exists(base + e)) << base << e << " left behind";
  }
  EXPECT_NE(slurp(d + "/emulator.log").find("stopped after"), std::string::npos)
      << slurp(d + "/emulator.log");
  bool controller_stopped = false;
  for (const auto& f : std::filesystem::directory_iterator(d)) {
    if (f.path().extension() == ".log" &&
        slurp(f.path().string()).find("stopped by SIGINT") != std::string::npos) {
      controller_stopped = true;
    }
  }
  EXPECT_TRUE(controller_stopped) << "no controller log says it was stopped by SIGINT";
}

}  // namespace
}  // namespace hil::test
