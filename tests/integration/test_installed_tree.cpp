// The programs find their configs at run time: an installed tree (cmake --install) runs
// from its own share/hil-arm, not from the source tree it was built from; a missing data
// folder is a clear error. The controller log names every column's unit; an
// experiment keeps its results and removes its logs unless --keep. Real processes over real
// sockets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/util/child_process.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

namespace fs = std::filesystem;
const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

std::string scratch(const std::string& what) {
  const std::string d = scratchPath(what);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run(const std::vector<std::string>& argv, const std::string& out,
        const std::vector<std::string>& env = {}) {
  std::vector<std::string> with_env = argv;
  if (!env.empty()) {
    with_env = {"/usr/bin/env"};
    with_env.insert(with_env.end(), env.begin(), env.end());
    with_env.insert(with_env.end(), argv.begin(), argv.end());
  }
  return ChildProcess::start(with_env, out).wait(std::chrono::minutes(5)).value_or(-1);
}

// The header line of a CSV file, split at commas.
std::vector<std::string> headerOf(const std::string& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

TEST(InstalledTree, RunsItsDefaultsFromItsOwnShareFolder) {
  const std::string prefix = scratch("prefix");
  ASSERT_EQ(run({HIL_CMAKE, "--install", HIL_BUILD_DIR, "--prefix", prefix}, prefix + ".log"), 0)
      << slurp(prefix + ".log");
  const std::string share = prefix + "/share/hil-arm";
  ASSERT_TRUE(fs::is_regular_file(share + "/configs/emulator/dobdpf.yaml"));
  ASSERT_TRUE(fs::is_regular_file(share + "/python/hil/v3/drive_pb2.py"));

  // The installed daemon's default config is the installed one: spoil it, and the
  // daemon names that file (not the source tree's, which is intact).
  const std::string config = share + "/configs/emulator/dobdpf.yaml";
  const std::string good = slurp(config);
  std::ofstream(config) << "robot_urdf: [not, a, path]\n";
  const std::string out = scratch("installed") + "/emulator.out";
  EXPECT_EQ(run({prefix + "/bin/hil-emulator", "--drive", uniqueEndpoint("drive"), "--session",
                 uniqueEndpoint("session"), "--telemetry", ""},
                out),
            2);
  EXPECT_NE(slurp(out).find(fs::weakly_canonical(config).string()), std::string::npos)
      << slurp(out);
  std::ofstream(config) << good;

  // The installed Python client finds the installed programs and protocol modules.
  const std::string py = prefix + "/python.out";
  ASSERT_EQ(run({"/usr/bin/python3", "-c",
                 "import sys; sys.path.insert(0, '" + share +
                     "/python'); import hil_arm; print(hil_arm.BIN_DIR)"},
                py),
            0)
      << slurp(py);
  EXPECT_NE(slurp(py).find(prefix + "/bin"), std::string::npos) << slurp(py);
}

// The whole tool installs: the live view and the MCAP export run from the prefix alone
// (their Python, the bundled page, the MCAP writer and its node packages in share/hil-arm).
TEST(InstalledTree, TheLiveViewAndTheMcapExportRunFromThePrefix) {
  const std::string prefix = scratch("prefix-web"), d = scratch("installed-web");
  ASSERT_EQ(run({HIL_CMAKE, "--install", HIL_BUILD_DIR, "--prefix", prefix}, prefix + ".log"), 0)
      << slurp(prefix + ".log");
  const std::string bin = prefix + "/bin", session = uniqueEndpoint("session"),
                    drive = uniqueEndpoint("drive");
  ChildProcess daemon = ChildProcess::start({bin + "/hil-emulator", "--drive", drive, "--session",
                                             session, "--telemetry", uniqueEndpoint("telemetry")},
                                            d + "/emulator.log");
  zmq::context_t ctx(1);
  ASSERT_TRUE(sessionAnswers(ctx, session)) << slurp(d + "/emulator.log");
  auto ctl = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {bin + "/hilctl", "--emulator", session});
    return run(args, d + "/hilctl.out");
  };
  ASSERT_EQ(ctl({"record", "start", d + "/run.hilrec"}), 0) << slurp(d + "/hilctl.out");
  ASSERT_EQ(
      run({bin + "/hil-controller", "--drive", drive, "--program", kData + "/short_move.yaml"},
          d + "/controller.out"),
      0)
      << slurp(d + "/controller.out");
  ASSERT_EQ(ctl({"record", "stop"}), 0) << slurp(d + "/hilctl.out");
  ASSERT_EQ(ctl({"record", "export", d + "/run.hilrec", "--mcap", d + "/run.mcap"}), 0)
      << slurp(d + "/hilctl.out");
  EXPECT_EQ(slurp(d + "/run.mcap").substr(0, 6), "\x89MCAP0") << "not an MCAP file";
  // The live view serves (its page from the prefix) until SIGTERM.
  ChildProcess web =
      ChildProcess::start({bin + "/hil-web", "--emulator", session, "--port", "0"}, d + "/web.out");
  EXPECT_TRUE(pollUntil(
      [&] { return slurp(d + "/web.out").find("serving http://") != std::string::npos; }, 1500))
      << slurp(d + "/web.out");
  EXPECT_EQ(web.stop(), 0) << slurp(d + "/web.out");
  EXPECT_EQ(daemon.stop(), 0);
}

TEST(InstalledTree, WithoutADataFolderTheProgramsSaySoAndWhere) {
  const std::string out = scratch("nodata") + "/controller.out";
  EXPECT_EQ(run({kBin + "/hil-controller", "--drive", uniqueEndpoint("drive"), "--program",
                 kData + "/short_move.yaml"},
                out, {"HIL_ARM_DATA_DIR=/nonexistent/hil"}),
            1);
  EXPECT_NE(slurp(out).find("no hil-arm data folder at /nonexistent/hil ($HIL_ARM_DATA_DIR)"),
            std::string::npos)
      << slurp(out);
}

// The log's columns are the controller's, over either drive transport.
class ControllerLogUnits : public OverDriveTransports<> {};

TEST_P(ControllerLogUnits, EveryColumnEndsInItsUnitOrIsACountOrAFlag) {
  const std::string d = scratch("units");
  ASSERT_EQ(run({kBin + "/hil-controller", "--drive", drive_, "--program",
                 kData + "/short_move.yaml", "--log", d + "/run.csv"},
                d + "/run.log"),
            0)
      << slurp(d + "/run.log");
  const std::vector<std::string> header = headerOf(d + "/run.csv");
  ASSERT_GT(header.size(), 30u);
  const std::regex unit(".*_(rad|v|permille|nm|m|m_s2|ns|counts)");
  const std::regex unitless("sequence|segment|.*_valid|.*_q[wxyz]");
  for (const std::string& c : header) {
    EXPECT_TRUE(std::regex_match(c, unit) || std::regex_match(c, unitless)) << c;
  }
  for (const char* c : {"q_ref1_rad", "q_motor5_rad", "voltage1_v", "tau_cmd3_nm", "x_ref_m",
                        "t1_x_m", "t1_qw", "t1_time_ns"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Transports, ControllerLogUnits, ::testing::ValuesIn(kDriveTransports));

// By default a run that ended well keeps what it is for (result.json, the summaries, the
// configs) and removes its logs, saying what it removed and how much it kept; --keep
// keeps everything.
TEST(ExperimentOutput, ARunKeepsItsResultsAndRemovesItsLogsUnlessKept) {
  for (const bool keep : {false, true}) {
    const std::string d = scratch(keep ? "kept" : "clean"), out = d + ".out";
    std::vector<std::string> argv{kBin + "/hilctl",
                                  "experiment",
                                  "dff-ctc",
                                  "--file",
                                  kData + "/dff_ctc_short.yaml",
                                  "--out",
                                  d,
                                  "--no-plot"};
    if (keep) argv.push_back("--keep");
    ASSERT_EQ(run(argv, out), 0) << slurp(out);
    size_t logs = 0;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string ext = e.path().extension().string();
      logs += ext == ".csv" || ext == ".log" ? 1 : 0;
    }
    EXPECT_TRUE(fs::exists(d + "/result.json"));
    if (keep) {
      EXPECT_GT(logs, 0u);
      EXPECT_NE(slurp(out).find("kept with the logs"), std::string::npos) << slurp(out);
    } else {
      EXPECT_EQ(logs, 0u);
      EXPECT_NE(slurp(out).find("output: " + d + ", "), std::string::npos) << slurp(out);
      EXPECT_NE(slurp(out).find(" kept; removed "), std::string::npos) << slurp(out);
      EXPECT_EQ(slurp(out).find("removed 0 log files"), std::string::npos) << slurp(out);
    }
  }
}

}  // namespace
}  // namespace hil::test
