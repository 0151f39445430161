// Recordings of any length on the real daemon: a disk that fills up (a small tmpfs the
// test mounts, and a write-failure seam that always runs) ends the recording, never the
// loop or the daemon, which says why; a size limit with rotation makes parts that each
// read alone and each replay bit for bit on their own (from the snapshot each starts with).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hilctl/recording_reader.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

std::string testDir(const std::string& what) {
  const std::string d = scratchPath(what);
  std::filesystem::create_directories(d);
  return d;
}

struct PartContents {
  uint32_t part = 0;
  uint64_t periods = 0, first = 0, last = 0, resets = 0;
  bool contiguous = true, truncated = false;
};

PartContents readPart(const std::string& path) {
  client::RecordingReader r(path);
  PartContents c;
  c.part = r.header().part();
  v3::RecordingEntry e;
  while (r.next(e)) {
    if (e.has_session()) {
      v3::SessionRequest req;
      if (req.ParseFromString(e.session().request()) && req.has_reset()) ++c.resets;
    }
    if (!e.has_period()) continue;
    const uint64_t s = e.period().sequence();
    c.contiguous = c.contiguous && (c.last == 0 || s == c.last + 1);
    if (c.first == 0) c.first = s;
    c.last = s;
    ++c.periods;
  }
  c.truncated = r.truncated();
  return c;
}

class RecordingLimits : public OverDriveTransports<> {
 protected:
  int runController(const std::string& log) {
    return ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kSrc + "/tests/data/short_move.yaml", "--name", "limits"},
                               log)
        .wait(std::chrono::minutes(2))
        .value_or(-1);
  }

  // Records into `dir` until the disk refuses; the daemon must go on serving, say why in
  // its status and its event log, and leave a file that reads to its last whole entry.
  void fillTheDisk(const std::string& rec_dir, const std::string& dir) {
    const std::string rec = rec_dir + "/full.hilrec", out = dir + "/hilctl.out";
    ASSERT_EQ(hilctl({"record", "start", rec}, out), 0) << slurp(out);
    ASSERT_EQ(hilctl({"reset"}, out), 0);
    // The loop goes on: the controller's runs complete (two: ~700 kB, more than the disk
    // takes after the 29 kB header and a 256 kB buffer).
    ASSERT_EQ(runController(dir + "/controller.log"), 0) << slurp(dir + "/controller.log");
    ASSERT_EQ(runController(dir + "/controller1.log"), 0) << slurp(dir + "/controller1.log");
    session::SessionClient s(ctx_, session_, std::chrono::milliseconds(3000));
    const DaemonStatus st = s.status();
    EXPECT_FALSE(st.recording);
    EXPECT_TRUE(st.recording_failed);
    EXPECT_NE(st.recording_stop_reason.find("No space left on device"), std::string::npos)
        << st.recording_stop_reason;
    ASSERT_EQ(hilctl({"status"}, out), 0);
    EXPECT_TRUE(lastJson(out).at("recording_failed").get<bool>()) << slurp(out);
    EXPECT_NE(slurp(log_).find("recording stopped: write failed: No space left on device"),
              std::string::npos)
        << slurp(log_);
    const PartContents c = readPart(rec);
    EXPECT_FALSE(c.truncated);
    EXPECT_TRUE(c.contiguous);
    EXPECT_GT(c.periods, 100u);
    EXPECT_LT(c.periods, st.commands_applied);  // it did stop before the run's end
    // And it still serves the drive and session channels: a second run, a new recording.
    EXPECT_EQ(runController(dir + "/controller2.log"), 0);
    EXPECT_GT(s.status().commands_applied, st.commands_applied);
  }
};

class RecordingOnAFailingDisk : public RecordingLimits {
 protected:
  void SetUp() override {
    ::setenv("HIL_TEST_RECORDING_FAIL_AFTER_BYTES", "400000", 1);
    RecordingLimits::SetUp();
    ::unsetenv("HIL_TEST_RECORDING_FAIL_AFTER_BYTES");
  }
};

TEST_P(RecordingOnAFailingDisk, AWriteFailureEndsTheRecordingAndTheDaemonServesOn) {
  fillTheDisk(testDir("seam"), testDir("seam"));
}

TEST_P(RecordingLimits, ASmallTmpfsFillsUpAndTheDaemonServesOn) {
  const std::string dir = testDir("tmpfs");
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=300k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs on " << dir << " (" << std::strerror(errno)
                 << "): needs root or CAP_SYS_ADMIN; the write-failure seam test covers it";
  }
  struct Unmount {
    std::string dir;
    ~Unmount() { ::umount2(dir.c_str(), MNT_DETACH); }
  } unmount{dir};
  // hilctl and the controller write their output off the full tmpfs.
  fillTheDisk(dir, testDir("tmpfs-work"));
}

// A copy of a part without its snapshot: a part as recordings made before snapshots were.
void writeWithoutSnapshot(const std::string& from, const std::string& to) {
  client::RecordingReader r(from);
  std::ofstream out(to, std::ios::binary);
  out.write("HILREC1\n", 8);
  v3::RecordingEntry e = [&] {
    v3::RecordingEntry h;
    *h.mutable_header() = r.header();
    return h;
  }();
  do {
    if (e.has_snapshot()) continue;
    const std::string bytes = e.SerializeAsString();
    for (uint64_t v = bytes.size();; v >>= 7) {  // the length as a varint
      out.put(static_cast<char>((v & 0x7f) | (v > 0x7f ? 0x80 : 0)));
      if (v <= 0x7f) break;
    }
    out << bytes;
  } while (r.next(e));
}

// Two controller runs recorded with a size limit and rotation: every part reads alone,
// none loses a period, and every part (those that start mid-run too) replays alone bit
// for bit from the snapshot it starts with. A part without one (as before snapshots)
// and without a reset is refused, saying why.
TEST_P(RecordingLimits, RotationMakesPartsThatEachReplayAloneBitForBit) {
  const std::string dir = testDir("rotation"), rec = dir + "/rot.hilrec", out = dir + "/out";
  // Emptied of the other transport's run too (its parts and replay folders).
  for (const auto& f : std::filesystem::directory_iterator(dir)) std::filesystem::remove_all(f);
  ASSERT_EQ(hilctl({"record", "start", rec, "--max-size", "150000", "--rotate"}, out), 0)
      << slurp(out);
  EXPECT_EQ(lastJson(out).at("part").get<int>(), 0);
  ASSERT_EQ(hilctl({"reset"}, out), 0);
  ASSERT_EQ(runController(dir + "/c1.log"), 0);
  ASSERT_EQ(hilctl({"reset"}, out), 0);  // the second run starts in a later part
  ASSERT_EQ(runController(dir + "/c2.log"), 0);
  ASSERT_EQ(hilctl({"record", "stop"}, out), 0);
  const uint32_t parts = lastJson(out).at("part").get<uint32_t>() + 1;
  ASSERT_GE(parts, 4u) << slurp(out);
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(3000));
  const uint64_t periods_run = s.status().commands_applied;

  uint64_t periods = 0, next = 0;
  std::vector<std::string> mid_run;
  for (uint32_t k = 0; k < parts; ++k) {
    const std::string p = k == 0 ? rec : dir + "/rot." + std::to_string(k) + ".hilrec";
    const PartContents c = readPart(p);
    EXPECT_EQ(c.part, k);
    EXPECT_FALSE(c.truncated) << p;
    EXPECT_TRUE(c.contiguous) << p;
    EXPECT_LE(std::filesystem::file_size(p), 150'000u) << p;
    if (next != 0 && c.periods > 0) {
      EXPECT_EQ(c.first, next) << p;
    }
    if (c.periods > 0) next = c.last + 1;
    periods += c.periods;
    if (c.periods < 2) continue;  // a last part may hold only the end of the run
    if (c.resets == 0) mid_run.push_back(p);
    EXPECT_EQ(hilctl({"replay", p, "--out", dir + "/replay"}, out), 0) << p << slurp(out);
    const nlohmann::json j = lastJson(out);
    EXPECT_TRUE(j.value("bit_identical", false)) << p << ": " << slurp(out);
    EXPECT_TRUE(j.value("restored_from_snapshot", false)) << p;
    // All its periods but the one whose size began the part (the snapshot holds it).
    EXPECT_GE(j.value("periods", uint64_t{0}) + (k > 0 ? 1 : 0), c.periods) << p;
  }
  EXPECT_EQ(periods, periods_run);  // nothing lost between the parts
  ASSERT_GE(mid_run.size(), 1u) << "a part that starts and ends mid-run";

  const std::string old = dir + "/old-style.hilrec";
  writeWithoutSnapshot(mid_run.front(), old);
  EXPECT_EQ(hilctl({"replay", old, "--out", dir + "/replay-old"}, out), 1);
  EXPECT_NE(lastJson(out).value("why", "").find("holds neither a snapshot"), std::string::npos)
      << slurp(out);
  ASSERT_EQ(hilctl({"record", "export", old, "--csv", dir + "/mid.csv"}, out), 0);
  EXPECT_GT(lastJson(out).at("periods").get<int>(), 10);
}

INSTANTIATE_TEST_SUITE_P(Transports, RecordingLimits, ::testing::ValuesIn(kDriveTransports));
INSTANTIATE_TEST_SUITE_P(Transports, RecordingOnAFailingDisk,
                         ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
