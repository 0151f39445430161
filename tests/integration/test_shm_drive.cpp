// The co-located drive transport (shm://) with real processes: a killed controller frees
// the lease at once, a killed emulator stops the controller at once with its drives off,
// an endpoint in use is refused, CURVE is refused on it (strangers are
// test_shm_hostile_peers.cpp's), and a run recorded over it is the same run, bit for bit,
// as one recorded over ZeroMQ ipc. No wall-clock bounds: every wait polls with a generous
// limit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_connect.h"
#include "hil/drive/shm_segment.h"
#include "raw_shm_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

class ShmDrive : public DaemonFixture {
 protected:
  bool shmDrive() const override { return true; }
  std::string dir() const {
    const std::string d = scratchPath("shm-drive");
    std::filesystem::create_directories(d);
    return d;
  }
  std::string longHold() const {
    const std::string path = dir() + "/long_hold.yaml";
    std::ofstream(path) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                           "    - {type: dwell, duration_s: 200}\n";
    return path;
  }
  ChildProcess controller(const std::string& drive, const std::string& program,
                          const std::string& log) const {
    return ChildProcess::start(
        {kBin + "/hil-controller", "--drive", drive, "--program", program, "--name", "recorded"},
        log);
  }
};

TEST_F(ShmDrive, AKilledControllerFreesTheLeaseAtOnce) {
  const std::string d = dir();
  ChildProcess c = controller(drive_, longHold(), d + "/killed.log");
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 1000; })) << slurp(log_);
  ASSERT_TRUE(s.status().controller_connected);
  c.signal(SIGKILL);
  (void)c.wait(std::chrono::minutes(1));
  // Over ZeroMQ a lockstep lease outlives a killed holder until the next Hello finds it
  // idle; here the socket's end of file is the holder's Goodbye.
  EXPECT_TRUE(pollUntil([&] { return !s.status().controller_connected; }))
      << "the lease outlived its killed holder";
  EXPECT_FALSE(s.status().drives_enabled);
  ChildProcess next = controller(drive_, kData + "/short_move.yaml", d + "/next.log");
  EXPECT_EQ(next.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(d + "/next.log");
}

TEST_F(ShmDrive, AKilledEmulatorStopsTheControllerAtOnceWithItsDrivesOff) {
  const std::string d = dir();
  ChildProcess c = controller(drive_, longHold(), d + "/orphan.log");
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 1000; })) << slurp(log_);
  daemon_.signal(SIGKILL);
  (void)daemon_.wait(std::chrono::minutes(1));
  daemon_ = ChildProcess();  // gone: nothing for TearDown to stop
  // Not the feedback timeout: the end of file, within a millisecond of the wait.
  ASSERT_EQ(c.wait(std::chrono::minutes(1)).value_or(-1), 1) << slurp(d + "/orphan.log");
  const std::string err = slurp(d + "/orphan.log");
  EXPECT_NE(err.find("drives disabled"), std::string::npos) << err;
  EXPECT_NE(err.find("closed the connection (it exited or was killed)"), std::string::npos) << err;
}

TEST_F(ShmDrive, ASecondDaemonOnTheEndpointIsRefusedWithTheHolder) {
  const std::string d = dir();
  ChildProcess second = ChildProcess::start({kBin + "/hil-emulator", "--drive", drive_, "--session",
                                             uniqueEndpoint("session2"), "--telemetry", ""},
                                            d + "/second.log");
  EXPECT_NE(second.wait(std::chrono::minutes(1)).value_or(0), 0);
  const std::string err = slurp(d + "/second.log");
  EXPECT_NE(err.find(drive_ + " is in use by pid " + std::to_string(daemon_.pid())),
            std::string::npos)
      << err;
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  EXPECT_NO_THROW(s.status()) << "the first daemon keeps serving";
}

TEST_F(ShmDrive, CurveOnAnShmEndpointIsRefusedSayingWhy) {
  const std::string d = dir();
  for (const char* who : {"server", "alice"}) {
    ASSERT_EQ(ChildProcess::start({kBin + "/hilctl", "keygen", d + "/" + who}, d + "/keygen.log")
                  .wait(std::chrono::minutes(1))
                  .value_or(-1),
              0)
        << slurp(d + "/keygen.log");
  }
  ChildProcess c = ChildProcess::start(
      {kBin + "/hil-controller", "--drive", drive_, "--program", kData + "/short_move.yaml",
       "--curve-key", d + "/alice.key", "--server-key", d + "/server.pub"},
      d + "/curve-controller.log");
  EXPECT_EQ(c.wait(std::chrono::minutes(1)).value_or(0), 1);
  EXPECT_NE(slurp(d + "/curve-controller.log").find("CURVE does not apply to shm://"),
            std::string::npos)
      << slurp(d + "/curve-controller.log");
  std::ofstream(d + "/allow.txt") << slurp(d + "/alice.pub");
  ChildProcess e =
      ChildProcess::start({kBin + "/hil-emulator", "--drive", uniqueShmDriveEndpoint(), "--session",
                           uniqueEndpoint("session"), "--telemetry", "", "--curve-key",
                           d + "/server.key", "--allow", d + "/allow.txt"},
                          d + "/curve-emulator.log");
  EXPECT_NE(e.wait(std::chrono::minutes(1)).value_or(0), 0);
  EXPECT_NE(slurp(d + "/curve-emulator.log").find("CURVE does not apply to shm://"),
            std::string::npos)
      << slurp(d + "/curve-emulator.log");
}

// The same run recorded by a daemon over shm:// and by one over ZeroMQ ipc: both replay
// bit-identical, and their periods export to the same bytes.
TEST_F(ShmDrive, ARunRecordedOverShmIsTheRunRecordedOverIpcBitForBit) {
  const std::string d = dir(), out = d + "/hilctl.out";
  const std::string ipc_drive = uniqueEndpoint("drive"), ipc_session = uniqueEndpoint("session");
  ChildProcess ipc_daemon = ChildProcess::start(
      {kBin + "/hil-emulator", "--drive", ipc_drive, "--session", ipc_session, "--telemetry", ""},
      d + "/ipc-emulator.log");
  auto recordRun = [&](const std::string& session, const std::string& drive,
                       const std::string& rec) {
    auto ctl = [&](std::vector<std::string> args) {
      std::vector<std::string> argv{kBin + "/hilctl", "--emulator", session, "--json"};
      argv.insert(argv.end(), args.begin(), args.end());
      return ChildProcess::start(argv, out).wait(std::chrono::minutes(2)).value_or(-1);
    };
    ASSERT_TRUE(pollUntil([&] { return ctl({"status"}) == 0; }, 500));
    ASSERT_EQ(ctl({"record", "start", rec}), 0);
    ASSERT_EQ(ctl({"payload", "2.2"}), 0);
    ASSERT_EQ(ctl({"reset"}), 0);
    ChildProcess c = controller(drive, kData + "/short_move.yaml", rec + ".controller.log");
    ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(rec + ".controller.log");
    ASSERT_EQ(ctl({"record", "stop"}), 0);
    ASSERT_EQ(ctl({"replay", rec, "--out", rec + ".replay"}), 0) << slurp(out);
    EXPECT_TRUE(lastJson(out).value("bit_identical", false)) << slurp(out);
    ASSERT_EQ(ctl({"record", "export", rec, "--csv", rec + ".csv"}), 0) << slurp(out);
  };
  recordRun(session_, drive_, d + "/over-shm.hilrec");
  recordRun(ipc_session, ipc_drive, d + "/over-ipc.hilrec");
  EXPECT_EQ(ipc_daemon.stop(), 0);
  const std::string shm_csv = slurp(d + "/over-shm.hilrec.csv");
  EXPECT_GT(shm_csv.size(), 10000u);
  EXPECT_TRUE(shm_csv == slurp(d + "/over-ipc.hilrec.csv"))
      << "the periods recorded over shm differ from those over ipc";
}

}  // namespace
}  // namespace hil::test
