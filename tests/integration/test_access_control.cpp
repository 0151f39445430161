// Access control on the real daemon: an endpoint off loopback without CURVE keys is
// refused at start; with keys, a client on the allow-list is served (session and a
// whole controller run over tcp), a client with an unknown key or without CURVE is
// refused and the refusal counted and logged, and told why (a key not allowed, CURVE
// required), and the daemon keeps serving.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/net/curve_keys.h"
#include "hil/session/session_client.h"
#include "hil/util/child_process.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

// ZeroMQ only, not over kDriveTransports: CURVE and tcp do not apply to shm:// (ShmDrive
// covers its credentials and its refusal of CURVE).
class AccessControl : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratchPath("curve");
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    for (const char* who : {"server", "alice", "mallory"}) {
      const auto code =
          ChildProcess::start({kBin + "/hilctl", "keygen", dir_ + "/" + who}, dir_ + "/keygen.log")
              .wait(std::chrono::seconds(10));
      ASSERT_EQ(code.value_or(-1), 0) << slurp(dir_ + "/keygen.log");
    }
    std::filesystem::copy_file(dir_ + "/alice.pub", dir_ + "/allow.txt");
    const int port = 30000 + static_cast<int>(getpid() % 15000) * 2;
    session_ = "tcp://127.0.0.1:" + std::to_string(port);
    drive_ = "tcp://127.0.0.1:" + std::to_string(port + 1);
  }
  net::Security as(const std::string& who) {
    return net::curveClient(dir_ + "/" + who + ".key", dir_ + "/server.pub");
  }
  // hilctl with the keys: alice's served, mallory's refused.
  void expectHilctlServedByKey() {
    const auto hilctl = [&](const std::string& who) {
      return ChildProcess::start(
                 {kBin + "/hilctl", "--emulator", session_, "--timeout-ms", "1000", "--curve-key",
                  dir_ + "/" + who + ".key", "--server-key", dir_ + "/server.pub", "status"},
                 dir_ + "/hilctl-" + who + ".log")
          .wait(std::chrono::seconds(20))
          .value_or(-1);
    };
    EXPECT_EQ(hilctl("alice"), 0) << slurp(dir_ + "/hilctl-alice.log");
    EXPECT_EQ(hilctl("mallory"), 1);
    EXPECT_NE(slurp(dir_ + "/hilctl-mallory.log").find("refused your CURVE key"), std::string::npos)
        << slurp(dir_ + "/hilctl-mallory.log");
  }
  // Without keys the client learns from the failed handshake that CURVE is required.
  void expectKeylessClientsTold() {
    const std::string open_log = dir_ + "/hilctl-without-keys.log";
    EXPECT_EQ(
        ChildProcess::start(
            {kBin + "/hilctl", "--emulator", session_, "--timeout-ms", "1000", "status"}, open_log)
            .wait(std::chrono::seconds(20))
            .value_or(-1),
        1);
    EXPECT_NE(slurp(open_log).find("requires CURVE: give --curve-key"), std::string::npos)
        << slurp(open_log);
    const std::string open_controller = dir_ + "/controller-without-keys.log";
    EXPECT_EQ(ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                   kSrc + "/tests/data/short_move.yaml"},
                                  open_controller)
                  .wait(std::chrono::minutes(1))
                  .value_or(-1),
              1);
    EXPECT_NE(slurp(open_controller).find("requires CURVE"), std::string::npos)
        << slurp(open_controller);
  }
  zmq::context_t ctx_{1};
  std::string dir_, session_, drive_;
};

TEST_F(AccessControl, AnEndpointOffLoopbackNeedsKeys) {
  const std::string log = dir_ + "/open.log";
  auto d = ChildProcess::start({kBin + "/hil-emulator", "--session", "tcp://0.0.0.0:1", "--drive",
                                "ipc://" + dir_ + "/d", "--telemetry", ""},
                               log);
  EXPECT_EQ(d.wait(std::chrono::seconds(10)).value_or(-1), 2);
  EXPECT_NE(slurp(log).find("not on loopback"), std::string::npos) << slurp(log);
}

// libzmq's tcp://SOURCE;ADDRESS form binds ADDRESS: a loopback source is no excuse.
TEST_F(AccessControl, ASourceAddressOnLoopbackDoesNotOpenABindOnEveryInterface) {
  const int port = 30000 + static_cast<int>(getpid() % 15000) * 2;
  const std::vector<std::pair<std::string, std::string>> forms{
      {"--drive", "tcp://127.0.0.1:0;0.0.0.0:" + std::to_string(port)},
      {"--telemetry", "tcp://127.0.0.1:0;*:" + std::to_string(port + 1)},
      {"--session", "tcp://0:" + std::to_string(port)}};
  for (const auto& [option, endpoint] : forms) {
    std::vector<std::string> argv{
        kBin + "/hil-emulator", "--session",   "ipc://" + dir_ + "/s", "--drive",
        "ipc://" + dir_ + "/d", "--telemetry", "ipc://" + dir_ + "/t"};
    for (size_t i = 1; i + 1 < argv.size(); i += 2) {
      if (argv[i] == option) argv[i + 1] = endpoint;
    }
    const std::string log = dir_ + "/source-form.log";
    auto d = ChildProcess::start(argv, log);
    EXPECT_EQ(d.wait(std::chrono::seconds(10)).value_or(-1), 2) << endpoint << ": " << slurp(log);
    EXPECT_NE(slurp(log).find("0.0.0.0"), std::string::npos) << slurp(log);
    EXPECT_NE(slurp(log).find("not on loopback"), std::string::npos) << slurp(log);
  }
}

TEST_F(AccessControl, AnAllowedKeyIsServedAnUnknownOneRefusedAndLogged) {
  const std::string log = dir_ + "/emulator.log";
  auto daemon =
      ChildProcess::start({kBin + "/hil-emulator", "--session", session_, "--drive", drive_,
                           "--telemetry", "ipc://" + dir_ + "/telemetry", "--curve-key",
                           dir_ + "/server.key", "--allow", dir_ + "/allow.txt"},
                          log);
  session::SessionClient alice(ctx_, session_, std::chrono::milliseconds(500), as("alice"));
  bool up = false;
  for (int i = 0; i < 20 && !up; ++i) {
    try {
      up = alice.status().joint_count == 5;
    } catch (const session::SessionTimeout&) {
    }
  }
  ASSERT_TRUE(up) << slurp(log);

  session::SessionClient mallory(ctx_, session_, std::chrono::milliseconds(500), as("mallory"));
  EXPECT_THROW(mallory.status(), session::SessionTimeout);
  session::SessionClient stranger(ctx_, session_, std::chrono::milliseconds(500));
  EXPECT_THROW(stranger.status(), session::SessionTimeout);

  // The allowed client still gets everything, a whole controller run included.
  alice.reset();
  const std::string clog = dir_ + "/controller.log";
  auto c = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kSrc + "/tests/data/short_move.yaml", "--curve-key",
                                dir_ + "/alice.key", "--server-key", dir_ + "/server.pub"},
                               clog);
  EXPECT_EQ(c.wait(std::chrono::minutes(1)).value_or(-1), 0) << slurp(clog);
  expectHilctlServedByKey();
  expectKeylessClientsTold();
  const auto s = alice.status();
  EXPECT_GT(s.commands_applied, 500u);
  EXPECT_GE(s.auth_refused, 1u);
  EXPECT_EQ(daemon.stop(), 0);
  EXPECT_NE(slurp(log).find("is not allowed"), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("refused a client without CURVE"), std::string::npos) << slurp(log);
}

}  // namespace
}  // namespace hil::test
