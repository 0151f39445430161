// The controller's CSV log (CycleLog): parts of a size limit that together are the whole
// log, and a disk that fills up, which ends the log at its last whole row and says so.
#include "hil/ctl/run/cycle_log.h"
#include "scratch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "one_joint.h"

namespace hil::ctl {
namespace {

// Writes `rows` cycles to a log at `path` with `limits`; returns nothing, the files speak.
void writeLog(const HandshakeInfo& hs, const std::string& path, const LogLimits& limits, int rows,
              CycleLog::WriteFn write = nullptr) {
  CycleLog log(hs, 0, nullptr, path, limits);
  if (write != nullptr) log.setWriteFn(write);
  hil_arm::RobotState st;
  st.q = JointVector::Constant(1, 0.25);
  st.tau_applied = JointVector::Constant(1, -1.5);
  hil_arm::Command cmd;
  cmd.joint_count = 1;
  ReferenceSample ref;
  ref.q = ref.qd = ref.qdd = JointVector::Zero(1);
  ref.cartesian.setZero();
  for (int k = 1; k <= rows; ++k) {
    st.time_ns = static_cast<int64_t>(k) * 1'000'000;
    cmd.sequence = static_cast<uint64_t>(k);
    log.add(st, ref, cmd);
    if (log.failed()) break;
  }
  log.finish();
}

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// --max-size, --rotate: parts of at most the size, each opening with the header, that
// together are the log written whole; with rotate, only the newest parts are left.
TEST(CycleLogParts, EachPartHasTheHeaderAndTogetherTheyAreTheWholeLog) {
  const HandshakeInfo hs = oneJoint();
  const std::string dir = hil::test::scratchPath("cycle-log-parts");
  std::filesystem::create_directories(dir);
  writeLog(hs, dir + "/whole.csv", {}, 500);
  const std::vector<std::string> whole = linesOf(dir + "/whole.csv");
  ASSERT_EQ(whole.size(), 501u);
  const uint64_t max = 2048;
  writeLog(hs, dir + "/parts.csv", {max, 0}, 500);
  std::vector<std::string> joined{whole[0]};
  size_t parts = 0;
  for (;; ++parts) {
    const std::string p = dir + "/parts.csv" + (parts ? "." + std::to_string(parts) : "");
    if (!std::filesystem::exists(p)) break;
    EXPECT_LE(std::filesystem::file_size(p), max) << p;
    const std::vector<std::string> lines = linesOf(p);
    ASSERT_GE(lines.size(), 2u) << p;
    EXPECT_EQ(lines[0], whole[0]) << p << ": its own header";
    joined.insert(joined.end(), lines.begin() + 1, lines.end());
  }
  EXPECT_GE(parts, 8u);
  EXPECT_EQ(joined, whole);
  writeLog(hs, dir + "/rotated.csv", {max, 3}, 500);
  EXPECT_FALSE(std::filesystem::exists(dir + "/rotated.csv"));
  size_t kept = 0;
  for (size_t i = 1; i < parts; ++i) {
    const bool here = std::filesystem::exists(dir + "/rotated.csv." + std::to_string(i));
    EXPECT_EQ(here, i + 3 >= parts) << i;
    kept += here ? 1 : 0;
  }
  EXPECT_EQ(kept, 3u);
  EXPECT_EQ(linesOf(dir + "/rotated.csv." + std::to_string(parts - 1)).back(), whole.back());
  EXPECT_THROW(writeLog(hs, dir + "/tiny.csv", {64, 0}, 1), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// A disk with room for `g_room` more bytes: then a short write, then ENOSPC.
uint64_t g_room = 0;
ssize_t fullDisk(int fd, const void* data, size_t size) {
  if (g_room == 0) {
    errno = ENOSPC;
    return -1;
  }
  const size_t n = std::min<uint64_t>(size, g_room);
  const ssize_t w = ::write(fd, data, n);
  g_room -= static_cast<uint64_t>(w);
  return w;
}

TEST(CycleLog, AFullDiskEndsTheLogAtItsLastWholeRowAndSaysSo) {
  const HandshakeInfo hs = oneJoint();
  const std::string dir = hil::test::scratchPath("cycle-log-full");
  std::filesystem::create_directories(dir);
  writeLog(hs, dir + "/whole.csv", {}, 3000);
  const std::vector<std::string> whole = linesOf(dir + "/whole.csv");
  // Room for the header, the first second's rows and a part of the next second's.
  g_room = std::filesystem::file_size(dir + "/whole.csv") / 2 + 17;
  EXPECT_THROW(
      {
        try {
          writeLog(hs, dir + "/full.csv", {}, 3000, fullDisk);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("cannot write log " + dir +
                                               "/full.csv: No space left on device"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
  const std::vector<std::string> cut = linesOf(dir + "/full.csv");
  // Whole rows only, each as in the log written whole: the partial one was cut off.
  ASSERT_GT(cut.size(), 1000u);
  ASSERT_LT(cut.size(), whole.size());
  for (size_t i = 0; i < cut.size(); ++i) ASSERT_EQ(cut[i], whole[i]) << "line " << i;
  std::ifstream in(dir + "/full.csv", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.back(), '\n');
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hil::ctl
