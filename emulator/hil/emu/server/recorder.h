#pragma once
// A recording file (hil.v1.RecordingEntry, length-delimited, after the "HILREC1\n" magic):
// a header with the schema and the emulator config, then every period, drive event and
// session event. Buffered; flushed at least once a second of wall time (a SIGKILL loses
// at most the last second) and on close (SIGTERM loses nothing).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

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

class Recorder {
 public:
  Recorder() = default;
  ~Recorder() { close(); }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Throws std::runtime_error naming the path if it cannot be created.
  void open(const std::string& path, std::span<const uint8_t> header_entry);
  // Appends one serialized RecordingEntry. False if the disk refused it (the recording
  // is then closed, and the error kept for status).
  bool write(std::span<const uint8_t> entry);
  // Flushes what is buffered if the last flush is 0.5 s old (the daemon calls this when
  // idle, so that a quiet recording is on disk too).
  void flushIfDue();
  void close();

  bool active() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }
  uint64_t entries() const { return entries_; }
  uint64_t bytes() const { return bytes_; }
  const std::string& lastError() const { return error_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_, error_;
  uint64_t entries_ = 0, bytes_ = 0;
  std::chrono::steady_clock::time_point last_flush_{};
  bool dirty_ = false;
};

}  // namespace hil::emu
