#pragma once
// Starts a real hil-emulator process on private endpoints for one test: ipc for the
// session and telemetry, ipc or shm:// for the drive channel (shmDrive()).
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "hil/session/session_client.h"
#include "hil/util/child_process.h"
#include "scratch.h"

namespace hil::test {

// In the test's scratch space: a daemon killed on purpose leaves its socket files there.
inline std::string uniqueEndpoint(const std::string& what) {
  static int counter = 0;
  return "ipc://" + scratchPath(std::to_string(++counter) + "-" + what);
}

inline std::string uniqueShmDriveEndpoint() {
  static int counter = 0;
  return "shm://hil-test-" + std::to_string(getpid()) + "-" + std::to_string(++counter) + "-drive";
}

//! True once a server at `session` answers a status request (`tries` x 200 ms at most): it
//! is up, its drive channel bound before its session channel.
inline bool sessionAnswers(zmq::context_t& ctx, const std::string& session, int tries = 50) {
  session::SessionClient probe(ctx, session, std::chrono::milliseconds(200));
  for (int i = 0; i < tries; ++i) {
    try {
      probe.status();
      return true;
    } catch (const session::SessionTimeout&) {
    }
  }
  return false;
}

//! The drive transports the controller-facing tests run over (TEST_P's parameter).
inline const char* const kDriveTransports[] = {"ipc", "shm"};

class DaemonFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    drive_ = shmDrive() ? uniqueShmDriveEndpoint() : uniqueEndpoint("drive");
    session_ = uniqueEndpoint("session");
    telemetry_ = uniqueEndpoint("telemetry");
    log_ = scratchPath("emulator.log");
    std::vector<std::string> argv{std::string(HIL_BIN_DIR) + "/hil-emulator",
                                  "--drive",
                                  drive_,
                                  "--session",
                                  session_,
                                  "--telemetry",
                                  telemetry_};
    for (const auto& a : extraArgs()) argv.push_back(a);
    daemon_ = ChildProcess::start(argv, log_);
    if (!sessionAnswers(ctx_, session_))
      FAIL() << "hil-emulator did not come up (log: " << log_ << ")";
  }
  virtual std::vector<std::string> extraArgs() const { return {}; }
  //! The drive channel on the co-located fast path (shm://) instead of ZeroMQ ipc.
  virtual bool shmDrive() const { return false; }
  // hilctl against this daemon, --json, its output to `out`; the exit code.
  int hilctl(const std::vector<std::string>& args, const std::string& out) {
    std::vector<std::string> argv{std::string(HIL_BIN_DIR) + "/hilctl", "--emulator", session_,
                                  "--json"};
    argv.insert(argv.end(), args.begin(), args.end());
    return ChildProcess::start(argv, out).wait(std::chrono::minutes(2)).value_or(-1);
  }
  void TearDown() override {
    if (daemon_.pid() > 0) {
      EXPECT_EQ(daemon_.stop(), 0) << "the daemon did not shut down cleanly";
    }
  }

  zmq::context_t ctx_{1};
  std::string drive_, session_, telemetry_, log_;
  ChildProcess daemon_;
};

//! `Base` (a DaemonFixture) over each of kDriveTransports: TEST_P, then
//! INSTANTIATE_TEST_SUITE_P(Transports, Suite, ::testing::ValuesIn(kDriveTransports)).
template <class Base = DaemonFixture>
class OverDriveTransports : public Base, public ::testing::WithParamInterface<const char*> {
 protected:
  bool shmDrive() const override { return std::string(this->GetParam()) == "shm"; }
};

}  // namespace hil::test
