// hil-controller on a disk that fills up (a small tmpfs the test mounts; it needs root or
// CAP_SYS_ADMIN, the unit tests' fault-injecting writer covers the rest): a log that cannot
// be written stops the run at once with the drives disabled and the lease released, names
// the file and the error, keeps the log's whole rows, gives the summary on stderr when it
// cannot be written either, and exits 3; so does a run stopped by SIGTERM whose summary
// the disk refuses. Never "before the program ran" after it ran.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "await_output.h"
#include "daemon_fixture.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;

class LogOnAFullDisk : public DaemonFixture {
 protected:
  void SetUp() override {
    DaemonFixture::SetUp();
    dir_ = scratchPath("full-disk");
    work_ = dir_ + "-work";
    std::filesystem::create_directories(dir_);
    std::filesystem::create_directories(work_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=256k") != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs on " << dir_ << " (" << std::strerror(errno)
                   << "): needs root or CAP_SYS_ADMIN; CycleLog's unit tests cover the rest";
    }
    mounted_ = true;
    program_ = work_ + "/hold.yaml";
    std::ofstream(program_) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                               "    - {type: dwell, duration_s: 100000}\n";
  }
  void TearDown() override {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    DaemonFixture::TearDown();
  }
  ChildProcess controller(std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> argv{kBin + "/hil-controller", "--drive", drive_, "--program",
                                  program_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return ChildProcess::start(argv, out);
  }
  // The daemon's view after the controller: no lease, drives off.
  void expectDrivesOffAndLeaseFree() {
    session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
    EXPECT_TRUE(pollUntil([&] { return !s.status().controller_connected; }));
    EXPECT_FALSE(s.status().drives_enabled);
  }
  std::string dir_, work_, program_;
  bool mounted_ = false;
};

TEST_F(LogOnAFullDisk, ALogTheDiskRefusesStopsTheRunSafelyAndSaysWhichFile) {
  const std::string csv = dir_ + "/run.csv", summary = dir_ + "/run.json";
  const std::string out = work_ + "/controller.out";
  ChildProcess c = controller({"--log", csv, "--summary", summary}, out);
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 3) << slurp(out);
  const std::string err = slurp(out);
  EXPECT_NE(err.find("drives disabled: cannot write log " + csv + ": No space left on device"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("cannot write summary " + summary + ": No space left on device"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("the summary instead:\n{\"cycles\":"), std::string::npos) << err;
  EXPECT_NE(err.find("stopped by a log that could not be written"), std::string::npos) << err;
  EXPECT_EQ(err.find("before the program ran"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(summary)) << "a partial summary was left";
  expectDrivesOffAndLeaseFree();
  // The log: whole rows only, each with the header's number of fields.
  std::ifstream in(csv);
  std::string header, line;
  ASSERT_TRUE(std::getline(in, header));
  const auto fields = std::count(header.begin(), header.end(), ',');
  size_t rows = 0;
  while (std::getline(in, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 100u);
  const std::string bytes = slurp(csv);
  EXPECT_EQ(bytes.back(), '\n');
}

TEST_F(LogOnAFullDisk, ASummaryTheDiskRefusesAfterSigtermIsGivenOnStderr) {
  {  // the disk full before the run
    std::ofstream fill(dir_ + "/fill", std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  const std::string summary = dir_ + "/run.json", out = work_ + "/sigterm.out";
  ChildProcess c = controller({"--log", work_ + "/run.csv", "--summary", summary}, out);
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 500; })) << slurp(out);
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(std::chrono::minutes(1)).value_or(-1), 3) << slurp(out);
  const std::string err = slurp(out);
  EXPECT_NE(err.find("cannot write summary " + summary + ": No space left on device"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("the summary instead:\n{\"cycles\":"), std::string::npos) << err;
  EXPECT_NE(err.find("stopped by SIGTERM after"), std::string::npos) << err;
  EXPECT_EQ(err.find("before the program ran"), std::string::npos) << err;
  expectDrivesOffAndLeaseFree();
}

}  // namespace
}  // namespace hil::test
