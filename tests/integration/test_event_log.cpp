// The daemon's event log on a real daemon: a controller's run leaves one line when the
// lease is granted and one when it is released, each naming the controller, and a
// session reset leaves a scenario line. Polls the log; no wall-clock bounds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "await_output.h"
#include "daemon_fixture.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Polls the daemon's log every 20 ms until it holds `what`, for a minute at most.
bool logShows(const std::string& log, const std::string& what) {
  return pollUntil([&] { return slurp(log).find(what) != std::string::npos; }, 3000);
}

class EventLog : public OverDriveTransports<> {};

TEST_P(EventLog, AControllersRunLeavesALeaseGrantedAndALeaseReleasedLineInTheDaemonLog) {
  const std::string dir = scratchPath("event-log");
  std::filesystem::create_directories(dir);
  const std::string program = dir + "/short_hold.yaml";
  std::ofstream(program) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                            "    - {type: dwell, duration_s: 0.2}\n";
  ChildProcess run = ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                          program, "--name", "event-log-test"},
                                         dir + "/controller.log");
  ASSERT_EQ(run.wait(std::chrono::minutes(2)), 0) << slurp(dir + "/controller.log");

  ASSERT_TRUE(logShows(log_, "lease released: controller 'event-log-test'")) << slurp(log_);
  const std::string text = slurp(log_);
  EXPECT_EQ(occurrences(text, "lease granted: controller 'event-log-test'"), 1u) << text;
  EXPECT_EQ(occurrences(text, "lease released: controller 'event-log-test'"), 1u) << text;
  EXPECT_LT(text.find("lease granted"), text.find("lease released")) << text;

  session::SessionClient client(ctx_, session_, std::chrono::seconds(5));
  client.reset({});
  EXPECT_TRUE(logShows(log_, "hil-emulator: scenario reset")) << slurp(log_);
}

INSTANTIATE_TEST_SUITE_P(Transports, EventLog, ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
