#pragma once
// A recording file (hil.v3.RecordingEntry, length-delimited, after the "HILREC1\n" magic):
// a header with the schema and the emulator config, then every period, drive event and
// session event. Its memory is one fixed buffer whatever the length: whole entries are
// written out when it is full and at least every 0.5 s of wall time (a SIGKILL loses at
// most that), and on close (SIGTERM loses nothing).
//
// With a size limit a part ends before the entry that would pass it; with rotation the
// recording goes on in the next part (run.hilrec, run.1.hilrec, ...), which starts with
// its own header and start entries (self-describing: any part reads on its own), and
// only the newest `keep_parts` are kept. A write the disk refuses (ENOSPC, EIO) ends the
// recording: the file is cut back to its last whole entry and the reason is kept.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hil::emu {

inline constexpr char kRecordingMagic[] = "HILREC1\n";  // 8 bytes

// Protobuf's base-128 varint (the length prefix of a length-delimited stream) into
// `out`, which has room for 10 bytes; returns the bytes written.
inline size_t putVarint(uint64_t v, uint8_t* out) {
  size_t n = 0;
  do {
    out[n++] = static_cast<uint8_t>((v & 0x7f) | (v > 0x7f ? 0x80 : 0));
    v >>= 7;
  } while (v);
  return n;
}

struct RecordingLimits {
  uint64_t max_part_bytes = 0;  // 0: no limit
  bool rotate = false;          // at the limit: a new part (else the recording stops)
  uint32_t keep_parts = 0;      // with rotation, the newest parts kept; 0: all
};

// The file name of part `k` (0: the path itself; k: "run.hilrec" -> "run.k.hilrec").
std::string recordingPartPath(const std::string& path, uint32_t part);

class Recorder {
 public:
  // The entries a part starts with (its header first), serialized; `part` from 0.
  using PartStart = std::function<std::vector<std::string>(uint32_t part)>;
  // One more start entry, after those, in the caller's own buffer (the emulator's state:
  // tens of kB that a part boundary in the cycle should not ask the heap for).
  using PartState = std::function<std::span<const uint8_t>(uint32_t part)>;
  // The system call the buffer is written out with: a seam for tests (a full disk).
  using WriteFn = ssize_t (*)(int fd, const void* data, size_t size);

  Recorder() = default;
  ~Recorder() { close(); }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Throws std::runtime_error naming the path if it cannot be created or written.
  void open(const std::string& path, PartStart start, RecordingLimits limits = {},
            PartState state = {});
  // Appends one serialized RecordingEntry. False if the recording is not (or no longer)
  // running: the disk refused it or the size limit ended it (see stopReason()).
  bool write(std::span<const uint8_t> entry);
  // Writes out what is buffered if the last write-out is 0.5 s old (the daemon calls this
  // when idle, so that a quiet recording is on disk too).
  void flushIfDue();
  void close();

  bool active() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }  // the first part
  std::string partPath() const { return recordingPartPath(path_, part_); }
  uint32_t part() const { return part_; }
  uint64_t entries() const { return entries_; }  // over all parts
  uint64_t bytes() const { return bytes_; }      // over all parts
  // Why the last recording stopped by itself (empty: it runs, or was stopped on request).
  const std::string& stopReason() const { return stop_reason_; }
  bool failed() const { return failed_; }  // stopped on a write the disk refused
  // True once after the recording stopped by itself: the daemon posts the event.
  bool takeStopped() {
    const bool s = stopped_;
    stopped_ = false;
    return s;
  }
  void setWriteFn(WriteFn fn) { write_fn_ = fn; }

  static constexpr size_t kBufferBytes = 256 * 1024;

 private:
  void openPart();
  bool append(std::span<const uint8_t> entry);
  bool flush();
  bool writeOut(const uint8_t* data, size_t size);
  void fail(const std::string& reason);
  bool nextPart();

  int fd_ = -1;
  std::string path_, stop_reason_;
  PartStart start_;
  PartState state_;
  RecordingLimits limits_;
  WriteFn write_fn_ = nullptr;
  std::unique_ptr<uint8_t[]> buffer_;
  size_t buffered_ = 0;
  uint64_t durable_ = 0;     // bytes of this part written out: whole entries only
  uint64_t part_bytes_ = 0;  // this part's bytes, buffered ones included
  uint64_t entries_ = 0, bytes_ = 0;
  uint32_t part_ = 0;
  uint64_t part_entries_ = 0;  // this part's, after its start entries
  bool stopped_ = false, failed_ = false;
  std::chrono::steady_clock::time_point last_flush_{};
};

}  // namespace hil::emu
