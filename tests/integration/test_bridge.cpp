// The same hil-controller binary against hil-bridge on the fake back end and against
// hil-emulator, as processes over real sockets: a dwell and a circle program, what the
// Hello says each time, a law that needs a sensor the bridge does not have, --check;
// hilctl status and watch against the bridge's session channel, and a request only an
// emulator serves refused with a typed error while the bridge goes on serving.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "daemon_fixture.h"
#include "hil/util/child_process.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

// Over both drive transports: hil-bridge's --drive takes shm:// as hil-emulator's does.
class BridgeRun : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = scratchPath("bridge");
    std::filesystem::create_directories(dir_);
    drive_ = std::string(GetParam()) == "shm" ? uniqueShmDriveEndpoint()
                                              : uniqueEndpoint("bridge-drive");
    session_ = uniqueEndpoint("bridge-session");
    bridge_ =
        ChildProcess::start({kBin + "/hil-bridge", kSrc + "/configs/bridge/fake_lockstep.yaml",
                             "--drive", drive_, "--session", session_},
                            dir_ + "/bridge.log");
    // A shm:// connect finds no server before the bind (ZeroMQ's waits for one); the drive
    // channel binds before the session channel, so a session answer means both are up.
    if (!sessionAnswers(ctx_, session_))
      FAIL() << "hil-bridge did not come up: " << slurp(dir_ + "/bridge.log");
  }
  void TearDown() override {
    if (bridge_.pid() > 0) {
      EXPECT_EQ(bridge_.stop(), 0) << slurp(dir_ + "/bridge.log");
    }
    EXPECT_NE(slurp(dir_ + "/bridge.log").find("outputs safe"), std::string::npos);
  }
  // hil-controller with `config` and `program` against `drive`; its exit code.
  int controller(const std::string& drive, const std::string& config, const std::string& program,
                 const std::string& name) {
    return ChildProcess::start(
               {kBin + "/hil-controller", "--drive", drive, "--config",
                kSrc + "/configs/controller/" + config, "--program", program, "--log",
                dir_ + "/" + name + ".csv", "--summary", dir_ + "/" + name + ".json"},
               dir_ + "/" + name + ".log")
        .wait(std::chrono::minutes(3))
        .value_or(-1);
  }
  // hilctl against the bridge's session endpoint: its exit code, its output in `out`.
  int hilctl(const std::vector<std::string>& args, std::string& out) {
    std::vector<std::string> argv = {kBin + "/hilctl", "--emulator", session_};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string log = dir_ + "/hilctl-" + std::to_string(++hilctl_runs_) + ".log";
    const int code = ChildProcess::start(argv, log).wait(std::chrono::minutes(1)).value_or(-1);
    out = slurp(log);
    return code;
  }
  zmq::context_t ctx_{1};
  std::string dir_, drive_, session_;
  ChildProcess bridge_;
  int hilctl_runs_ = 0;
};

TEST_P(BridgeRun, HilctlStatusAndWatchWorkAgainstTheBridgeAndEmulatorOnlyRequestsAreRefused) {
  std::string out;
  ASSERT_EQ(hilctl({"status", "--json"}, out), 0) << out << slurp(dir_ + "/bridge.log");
  EXPECT_NE(out.find("\"server_kind\":\"SERVER_KIND_BRIDGE\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"robot_name\":\"dobdpf_5dof\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"joint_count\":5"), std::string::npos) << out;
  EXPECT_NE(out.find("\"drive_interface\":\"fake plant\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"controller_connected\":false"), std::string::npos) << out;
  // A dwell leaves its lease events in the bridge's log, and its periods in the status.
  ASSERT_EQ(controller(drive_, "dobdpf_bridge_fake.yaml", kSrc + "/tests/data/bridge_dwell.yaml",
                       "dwell"),
            0)
      << slurp(dir_ + "/dwell.log");
  ASSERT_EQ(hilctl({"status", "--json"}, out), 0) << out;
  EXPECT_EQ(out.find("\"step\":0,"), std::string::npos) << out;
  EXPECT_NE(out.find("\"watchdog_periods\":20"), std::string::npos) << out;
  for (const std::string verb : {"reset", "truth"}) {
    ASSERT_EQ(hilctl({verb}, out), 1) << out;
    EXPECT_NE(out.find("refused (unimplemented)"), std::string::npos) << out;
    EXPECT_NE(out.find("is not served by a bridge"), std::string::npos) << out;
  }
  // Still serving; a watch into a pipe: one line per frame, the lease events of the dwell.
  ASSERT_EQ(hilctl({"watch", "--count", "2", "--rate", "20"}, out), 0) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
  EXPECT_NE(out.find("server=hil-bridge"), std::string::npos) << out;
  EXPECT_NE(out.find("lease=free"), std::string::npos) << out;
  EXPECT_NE(out.find("flange_mm=-"), std::string::npos) << out;
  EXPECT_NE(out.find("event=\"lease granted: controller '"), std::string::npos) << out;
  EXPECT_NE(out.find("event=\"lease released: controller '"), std::string::npos) << out;
}

TEST_P(BridgeRun, TheControllerRunsADwellAndACircleOnTheFakeBackEndAndSaysItTalksToTheBridge) {
  for (const std::string program : {"bridge_dwell", "bridge_circle"}) {
    const int code = controller(drive_, "dobdpf_bridge_fake.yaml",
                                kSrc + "/tests/data/" + program + ".yaml", program);
    const std::string log = slurp(dir_ + "/" + program + ".log");
    ASSERT_EQ(code, 0) << log << slurp(dir_ + "/bridge.log");
    EXPECT_NE(log.find("drives of dobdpf_5dof by hil-bridge: fake plant, 5 joints, sensors: "
                       "encoders only"),
              std::string::npos)
        << log;
    const std::string csv = slurp(dir_ + "/" + program + ".csv");
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), program == "bridge_circle" ? 4000 : 400);
  }
  const std::string events = slurp(dir_ + "/bridge.log");
  EXPECT_NE(events.find("hil-bridge: lease granted"), std::string::npos) << events;
  EXPECT_NE(events.find("hil-bridge: lease released"), std::string::npos) << events;
}

TEST_P(BridgeRun, ALawThatNeedsATrackerIsRefusedBeforeEnablingBecauseTrackersAreOptionalSensors) {
  const int code =
      controller(drive_, "dobdpf_tracker_dpf.yaml", kSrc + "/tests/data/bridge_dwell.yaml", "dpf");
  EXPECT_NE(code, 0);
  EXPECT_NE(slurp(dir_ + "/dpf.log").find("lists no tracker"), std::string::npos)
      << slurp(dir_ + "/dpf.log");
  // The conventional law needs none: the same bridge serves it straight after.
  EXPECT_EQ(controller(drive_, "dobdpf_bridge_fake.yaml", kSrc + "/tests/data/bridge_dwell.yaml",
                       "after"),
            0)
      << slurp(dir_ + "/after.log");
}

INSTANTIATE_TEST_SUITE_P(Transports, BridgeRun, ::testing::ValuesIn(kDriveTransports));

class EmulatorForBridgeComparison : public OverDriveTransports<> {
  std::vector<std::string> extraArgs() const override {
    return {"--config", kSrc + "/configs/emulator/dobdpf.yaml", "--timing", "lockstep"};
  }
};

TEST_P(EmulatorForBridgeComparison, TheSameControllerBinaryRunsTheDwellOnTheEmulatorAndSaysSo) {
  const std::string dir = scratchPath("bridge-emu");
  std::filesystem::create_directories(dir);
  const int code = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--config",
                                        kSrc + "/configs/controller/dobdpf_conventional.yaml",
                                        "--program", kSrc + "/tests/data/bridge_dwell.yaml"},
                                       dir + "/run.log")
                       .wait(std::chrono::minutes(2))
                       .value_or(-1);
  const std::string log = slurp(dir + "/run.log");
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("by hil-emulator: emulated plant (dobdpf.yaml)"), std::string::npos) << log;
}

INSTANTIATE_TEST_SUITE_P(Transports, EmulatorForBridgeComparison,
                         ::testing::ValuesIn(kDriveTransports));

TEST(BridgeCommandLine, CheckReportsEveryJointAtZeroVoltsAndHelpListsTheExitCodes) {
  const std::string out = scratchPath("bridge-check.log");
  const int code = ChildProcess::start({kBin + "/hil-bridge", kSrc + "/configs/bridge/fake.yaml",
                                        "--check", "--check-periods", "20"},
                                       out)
                       .wait(std::chrono::seconds(30))
                       .value_or(-1);
  const std::string text = slurp(out);
  EXPECT_EQ(code, 0) << text;
  for (int j = 1; j <= 5; ++j) {
    EXPECT_NE(text.find("joint" + std::to_string(j) + "     analog out 1/" + std::to_string(j - 1) +
                        " at 0 V"),
              std::string::npos)
        << text;
  }
  EXPECT_NE(text.find("e-stop 2/15: closed"), std::string::npos) << text;
  EXPECT_NE(text.find("outputs left safe"), std::string::npos) << text;
  EXPECT_EQ(
      ChildProcess::start({kBin + "/hil-bridge", "--help"}, out).wait(std::chrono::seconds(30)), 0);
  EXPECT_NE(slurp(out).find("Exit codes"), std::string::npos);
  // A config error names the file and the key, exit 2.
  EXPECT_EQ(ChildProcess::start({kBin + "/hil-bridge", kSrc + "/tests/data/bridge_dwell.yaml"}, out)
                .wait(std::chrono::seconds(30)),
            2);
  EXPECT_NE(slurp(out).find("bridge_dwell.yaml: program"), std::string::npos) << slurp(out);
}

// SCHED_FIFO and mlockall really refused: as root without CAP_SYS_NICE and CAP_IPC_LOCK
// (setpriv), and for anyone with RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0 (prlimit). The
// bridge warns once each, in one line that says what it costs, and serves on.
TEST(BridgeRealtimePriority, RefusedPriorityAndLockingAreOneWarningEachAndTheBridgeServesOn) {
  const std::string dir = scratchPath("bridge-nort");
  std::filesystem::create_directories(dir);
  const std::string session = uniqueEndpoint("bridge-nort-session");
  std::vector<std::string> argv;
  if (geteuid() == 0) argv = {"/usr/bin/setpriv", "--bounding-set", "-sys_nice,-ipc_lock", "--"};
  const std::vector<std::string> bridge = {"/usr/bin/prlimit",
                                           "--rtprio=0",
                                           "--memlock=0",
                                           kBin + "/hil-bridge",
                                           kSrc + "/configs/bridge/fake.yaml",
                                           "--drive",
                                           uniqueEndpoint("bridge-nort-drive"),
                                           "--session",
                                           session};
  argv.insert(argv.end(), bridge.begin(), bridge.end());
  ChildProcess process = ChildProcess::start(argv, dir + "/bridge.log");
  // Serving: status answers (the realtime loop runs its periods) until SIGTERM.
  const std::string status = dir + "/status.log";
  int code = -1;
  for (int attempt = 0; attempt < 50 && code != 0; ++attempt) {
    code = ChildProcess::start({kBin + "/hilctl", "--emulator", session, "--timeout-ms", "2000",
                                "--json", "status"},
                               status)
               .wait(std::chrono::seconds(30))
               .value_or(-1);
  }
  EXPECT_EQ(code, 0) << slurp(status) << slurp(dir + "/bridge.log");
  EXPECT_NE(slurp(status).find("\"timing_mode\":\"TIMING_MODE_REALTIME\""), std::string::npos)
      << slurp(status);
  EXPECT_EQ(process.stop(), 0) << slurp(dir + "/bridge.log");
  const std::string log = slurp(dir + "/bridge.log");
  EXPECT_NE(log.find("hil-bridge: SCHED_FIFO not available (Operation not permitted), running "
                     "at normal priority"),
            std::string::npos)
      << log;
#if !defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer intercepts mlockall and returns success without locking anything.
  EXPECT_NE(log.find("hil-bridge: mlockall failed"), std::string::npos) << log;
#endif
  EXPECT_NE(log.find("outputs safe"), std::string::npos) << log;
}

}  // namespace
}  // namespace hil::test
