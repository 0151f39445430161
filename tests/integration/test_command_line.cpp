// The three programs' command lines without a daemon: --version, a verb's --help with the
// global options, --json output of `faults --list`, and failures as JSON objects.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon_fixture.h"
#include "hil/util/child_process.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;

// The exit code of `argv`, its stdout and stderr together in `text`.
int runProgram(const std::vector<std::string>& argv, std::string& text) {
  const std::string out = scratchPath("command-line.txt");
  const int code = ChildProcess::start(argv, out).wait(std::chrono::seconds(10)).value_or(-1);
  text = slurp(out);
  return code;
}

TEST(CommandLine, EveryProgramPrintsTheProjectVersion) {
  for (const char* program : {"hil-emulator", "hil-controller", "hilctl"}) {
    std::string text;
    EXPECT_EQ(runProgram({kBin + "/" + program, "--version"}, text), 0) << program;
    EXPECT_EQ(text.rfind("0.", 0), 0u) << program << ": " << text;
  }
}

TEST(CommandLine, AVerbsHelpListsTheGlobalOptionsAndTheExitCodes) {
  std::string text;
  EXPECT_EQ(runProgram({kBin + "/hilctl", "replay", "--help"}, text), 0);
  EXPECT_NE(text.find("--allow-truncated"), std::string::npos) << text;  // its own
  EXPECT_NE(text.find("Global options"), std::string::npos) << text;
  for (const char* global : {"--emulator", "--json", "--timeout-ms", "--curve-key"}) {
    EXPECT_NE(text.find(global), std::string::npos) << global << " missing in:\n" << text;
  }
  EXPECT_NE(text.find("Exit codes"), std::string::npos) << text;
}

TEST(CommandLine, TheFaultCatalogueComesAsJsonWithJson) {
  std::string text;
  ASSERT_EQ(runProgram({kBin + "/hilctl", "--json", "faults", "--list"}, text), 0);
  const auto j = nlohmann::json::parse(text);  // one object, nothing else
  ASSERT_GT(j.at("faults").size(), 3u) << text;
  EXPECT_TRUE(j.at("faults").at(0).contains("params")) << text;
  ASSERT_EQ(runProgram({kBin + "/hilctl", "faults", "--list"}, text), 0);
  EXPECT_FALSE(nlohmann::json::accept(text));  // text, not JSON
}

TEST(CommandLine, WithJsonAFailureIsOneErrorObject) {
  std::string text;
  EXPECT_EQ(runProgram({kBin + "/hilctl", "--json", "--emulator", "ipc:///tmp/hil-test-nobody",
                        "--timeout-ms", "300", "status"},
                       text),
            1);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("error").at("code"), "failed") << text;
  EXPECT_FALSE(j.at("error").at("message").get<std::string>().empty());
  // A command-line error: CLI11's exit code, and the object.
  const int code = runProgram({kBin + "/hilctl", "--json", "payload", "--no-such-option"}, text);
  EXPECT_GE(code, 100);
  EXPECT_LE(code, 114);
  EXPECT_EQ(nlohmann::json::parse(text).at("error").at("code"), "usage") << text;
}

// A typo in an experiment's reference rows is refused with the key, before any run.
TEST(CommandLine, AnUnknownKeyInAnExperimentsPaperRowsIsNamed) {
  const std::string file = scratchPath("paper-typo.yaml");
  std::ofstream(file)
      << "emulator_config: " << HIL_SOURCE_DIR << "/configs/emulator/dobdpf.yaml\n"
      << "controllers: {conventional: " << HIL_SOURCE_DIR
      << "/configs/controller/dobdpf_conventional.yaml}\n"
      << "cases: [{controller: conventional, payload_kg: 0.0}]\n"
      << "paper: [{controller: conventional, payload_kg: 0.0, peak: 1.8, rsm: 0.59, "
         "std: 0.31}]\n"
      << "program: {segments: [{type: dwell, duration_s: 0.1, tag: contour}]}\n";
  std::string text;
  EXPECT_EQ(
      runProgram({kBin + "/hilctl", "experiment", "circle", "--file", file, "--no-plot"}, text), 1);
  EXPECT_NE(text.find("rsm"), std::string::npos) << text;
  EXPECT_NE(text.find(file), std::string::npos) << text;
}

}  // namespace
}  // namespace hil::test

namespace hil::test {
namespace {

// hil-controller --rt-priority where SCHED_FIFO and mlockall are refused (as root without
// CAP_SYS_NICE and CAP_IPC_LOCK, and with RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0): one
// warning each, as the daemons give it, and the run goes on to its end.
TEST_F(DaemonFixture, ControllerRealtimePriorityRefusedIsOneWarningEachAndTheRunGoesOn) {
  const std::string out = scratchPath("ctl-rt.out");
  std::vector<std::string> argv;
  if (geteuid() == 0) argv = {"/usr/bin/setpriv", "--bounding-set", "-sys_nice,-ipc_lock", "--"};
  const std::vector<std::string> controller = {
      "/usr/bin/prlimit", "--rtprio=0",
      "--memlock=0",      std::string(HIL_BIN_DIR) + "/hil-controller",
      "--drive",          drive_,
      "--program",        std::string(HIL_TEST_DATA) + "/short_move.yaml",
      "--rt-priority"};
  argv.insert(argv.end(), controller.begin(), controller.end());
  EXPECT_EQ(ChildProcess::start(argv, out).wait(std::chrono::minutes(2)).value_or(-1), 0)
      << slurp(out);
  const std::string text = slurp(out);
  EXPECT_NE(text.find("hil-controller: SCHED_FIFO not available (Operation not permitted), "
                      "running at normal priority"),
            std::string::npos)
      << text;
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_NE(text.find("hil-controller: mlockall failed"), std::string::npos) << text;
#endif
}

}  // namespace
}  // namespace hil::test
