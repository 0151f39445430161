// The recorder's file whatever its length: a disk that refuses a write ends the recording
// with the file cut back to its last whole entry (readable to its end) and the reason
// kept; a size limit ends it or, with rotation, starts a new part that reads on its own;
// only the newest parts are kept.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include "hil/emu/server/recorder.h"
#include "hilctl/recording_reader.h"
#include "scratch.h"

namespace hil::emu {
namespace {

std::string dir() {
  const std::string d = hil::test::scratchPath("recorder");
  std::filesystem::create_directories(d);
  return d;
}

std::string serialized(const v3::RecordingEntry& e) {
  return e.SerializeAsString();
}

// A part's header says which part it is; a part has no other start entries here.
Recorder::PartStart header() {
  return [](uint32_t part) {
    v3::RecordingEntry e;
    e.mutable_header()->set_part(part);
    e.mutable_header()->set_emulator_config_yaml(std::string(300, 'c'));
    return std::vector<std::string>{serialized(e)};
  };
}

// A period of about 600 bytes with its sequence number.
std::string period(uint64_t sequence) {
  v3::RecordingEntry e;
  e.mutable_period()->set_sequence(sequence);
  for (int i = 0; i < 70; ++i) e.mutable_period()->add_link_position_rad(0.5 * i);
  return serialized(e);
}

bool write(Recorder& r, const std::string& bytes) {
  return r.write({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

// The periods' sequence numbers in a file, which must read to its end.
std::vector<uint64_t> sequences(const std::string& path, uint32_t expected_part) {
  client::RecordingReader reader(path);
  EXPECT_EQ(reader.header().part(), expected_part) << path;
  std::vector<uint64_t> out;
  v3::RecordingEntry e;
  while (reader.next(e)) {
    if (e.has_period()) out.push_back(e.period().sequence());
  }
  EXPECT_FALSE(reader.truncated()) << path;
  return out;
}

// A disk with room for `g_room` more bytes: then ENOSPC, after a short write.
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

TEST(Recorder, AFullDiskEndsTheRecordingAndTheFileReadsToItsLastWholeEntry) {
  const std::string path = dir() + "/full.hilrec";
  Recorder r;
  r.setWriteFn(fullDisk);
  const uint64_t room = 3 * Recorder::kBufferBytes + 12345;
  g_room = room;  // the header's and three buffers' write-outs fit; the next is cut short
  r.open(path, header());
  uint64_t written = 0;
  while (write(r, period(written + 1))) ++written;
  EXPECT_FALSE(r.active());
  EXPECT_TRUE(r.failed());
  EXPECT_NE(r.stopReason().find("No space left on device"), std::string::npos) << r.stopReason();
  EXPECT_TRUE(r.takeStopped());
  EXPECT_FALSE(r.takeStopped());  // once
  // Three whole buffers are on disk; the short write that filled the disk was cut off
  // again (else the file would be `room` bytes, ending in a partial entry).
  const std::vector<uint64_t> seq = sequences(path, 0);
  ASSERT_FALSE(seq.empty());
  EXPECT_LT(std::filesystem::file_size(path), room - 1000);
  EXPECT_GT(std::filesystem::file_size(path), 3 * Recorder::kBufferBytes - 4000);
  for (size_t i = 0; i < seq.size(); ++i) ASSERT_EQ(seq[i], i + 1);
  EXPECT_LT(seq.size(), written);  // what was in the buffer at the failure is not there
  EXPECT_FALSE(write(r, period(written + 1)));  // and nothing more is taken
}

TEST(Recorder, ASizeLimitWithoutRotationEndsTheRecordingWithinIt) {
  const std::string path = dir() + "/limit.hilrec";
  Recorder r;
  r.open(path, header(), {100'000, false, 0});
  uint64_t written = 0;
  while (write(r, period(written + 1)) && written < 10'000) ++written;
  EXPECT_FALSE(r.active());
  EXPECT_FALSE(r.failed());
  EXPECT_NE(r.stopReason().find("size limit of 100000 bytes"), std::string::npos);
  EXPECT_LE(std::filesystem::file_size(path), 100'000u);
  EXPECT_EQ(sequences(path, 0).size(), written);  // everything taken is on disk
  EXPECT_GT(written, 100u);
}

TEST(Recorder, RotationMakesPartsThatEachReadAloneAndKeepsTheNewest) {
  const std::string path = dir() + "/rot.hilrec";
  for (uint32_t k = 0; k < 20; ++k) std::filesystem::remove(recordingPartPath(path, k));
  EXPECT_EQ(recordingPartPath(path, 2), dir() + "/rot.2.hilrec");
  Recorder r;
  r.open(path, header(), {50'000, true, 3});
  const uint64_t total = 1000;  // ~600 kB: 12 or 13 parts of 50 kB
  for (uint64_t s = 1; s <= total; ++s) ASSERT_TRUE(write(r, period(s)));
  r.close();
  const uint32_t last = r.part();
  ASSERT_GE(last, 10u);
  EXPECT_EQ(r.stopReason(), "");
  // The three newest parts are there, the others gone; each starts with its header and
  // carries on where the part before it ended.
  for (uint32_t k = 0; k + 3 <= last; ++k) {
    EXPECT_FALSE(std::filesystem::exists(recordingPartPath(path, k))) << k;
  }
  uint64_t next = 0;
  for (uint32_t k = last - 2; k <= last; ++k) {
    const std::string p = recordingPartPath(path, k);
    EXPECT_LE(std::filesystem::file_size(p), 50'000u) << p;
    const std::vector<uint64_t> seq = sequences(p, k);
    ASSERT_FALSE(seq.empty()) << p;
    if (next != 0) {
      EXPECT_EQ(seq.front(), next) << p;
    }
    for (size_t i = 1; i < seq.size(); ++i) ASSERT_EQ(seq[i], seq[i - 1] + 1) << p;
    next = seq.back() + 1;
  }
  EXPECT_EQ(next, total + 1);
}

TEST(Recorder, AFileThatCannotBeCreatedIsRefusedByName) {
  Recorder r;
  try {
    r.open("/nonexistent-dir/x.hilrec", header());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.hilrec"), std::string::npos);
  }
  EXPECT_FALSE(r.active());
}

}  // namespace
}  // namespace hil::emu
