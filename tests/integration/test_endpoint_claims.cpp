// Two daemons on overlapping ipc endpoints: the second is refused before it binds
// anything, with the pid that holds the endpoint; the first keeps serving. A stale socket
// file is replaced; at exit a daemon removes only the socket files it created.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cstring>
#include <filesystem>

#include "daemon_fixture.h"
#include "hil/net/ipc_socket_files.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

std::string pathOf(const std::string& endpoint) {
  return endpoint.substr(std::strlen("ipc://"));
}

// A socket file nobody listens on: what a SIGKILLed daemon leaves.
void makeStaleSocketFile(const std::string& path) {
  std::filesystem::remove(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  ::close(fd);
  ASSERT_TRUE(std::filesystem::is_socket(path));
}

using EndpointClaims = DaemonFixture;

TEST_F(EndpointClaims, ASecondDaemonOnTheFirstsDriveEndpointIsRefusedWithTheHolder) {
  const std::string log = scratchPath("second-daemon.log");
  // Only --session changed: drive and telemetry are the first daemon's.
  ChildProcess second = ChildProcess::start({kBin + "/hil-emulator", "--drive", drive_, "--session",
                                             uniqueEndpoint("session2"), "--telemetry", telemetry_},
                                            log);
  EXPECT_EQ(second.wait(std::chrono::minutes(2)).value_or(-1), 2) << slurp(log);
  const std::string err = slurp(log);
  EXPECT_NE(err.find("in use by pid " + std::to_string(daemon_.pid())), std::string::npos) << err;
  // The first daemon's files are still there and reachable.
  for (const auto* e : {&drive_, &session_, &telemetry_}) {
    EXPECT_EQ(net::unixSocketListener(pathOf(*e)), daemon_.pid()) << *e;
  }
  const std::string out = scratchPath("after-second.log");
  ChildProcess c = ChildProcess::start(
      {kBin + "/hil-controller", "--drive", drive_, "--program", kData + "/short_move.yaml"}, out);
  EXPECT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(out);
}

TEST_F(EndpointClaims, ADaemonGivenTheSameEndpointTwiceIsRefused) {
  const std::string log = scratchPath("twice.log");
  const std::string e = uniqueEndpoint("twice");
  ChildProcess d = ChildProcess::start(
      {kBin + "/hil-emulator", "--drive", e, "--session", e, "--telemetry", ""}, log);
  EXPECT_EQ(d.wait(std::chrono::minutes(2)).value_or(-1), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("given twice"), std::string::npos) << slurp(log);
}

TEST(EndpointClaimsAlone, AStaleSocketFileIsReplacedAndOnlyOwnFilesAreRemovedAtExit) {
  zmq::context_t ctx(1);
  const std::string drive = uniqueEndpoint("stale-drive"), session = uniqueEndpoint("stale-s"),
                    telemetry = uniqueEndpoint("stale-t");
  makeStaleSocketFile(pathOf(drive));
  const std::string log = scratchPath("stale.log");
  ChildProcess d = ChildProcess::start(
      {kBin + "/hil-emulator", "--drive", drive, "--session", session, "--telemetry", telemetry},
      log);
  ASSERT_TRUE(sessionAnswers(ctx, session, 300)) << slurp(log);
  EXPECT_EQ(net::unixSocketListener(pathOf(drive)), d.pid());
  // Someone else's file where the daemon's telemetry file was: not the daemon's to remove.
  std::filesystem::remove(pathOf(telemetry));
  makeStaleSocketFile(pathOf(telemetry));
  EXPECT_EQ(d.stop(), 0) << slurp(log);
  EXPECT_FALSE(std::filesystem::exists(pathOf(drive)));
  EXPECT_FALSE(std::filesystem::exists(pathOf(session)));
  EXPECT_TRUE(std::filesystem::exists(pathOf(telemetry))) << "another's file was removed";
  std::filesystem::remove(pathOf(telemetry));
}

}  // namespace
}  // namespace hil::test
