#pragma once
// Reads a hil-emulator recording: the magic, then length-delimited RecordingEntry
// messages. A recording cut short by a SIGKILL ends in a partial entry; the reader stops
// before it and says so.
#include <cstdint>
#include <fstream>
#include <string>

#include "hil/v3/session.pb.h"
#include "hil/v3/telemetry.pb.h"

namespace hil::client {

class RecordingReader {
 public:
  // Throws std::runtime_error naming the file if it is not a recording.
  explicit RecordingReader(const std::string& path);
  const v3::RecordingHeader& header() const { return header_; }
  // The next entry after the header; false at the end (or at a truncated tail).
  bool next(v3::RecordingEntry& entry);
  bool truncated() const { return truncated_; }
  uint64_t entries() const { return entries_; }

 private:
  std::string path_;
  std::ifstream in_;
  v3::RecordingHeader header_;
  bool truncated_ = false;
  uint64_t entries_ = 0;
};

// Whether the recording ends in a partial entry (reads it through).
bool recordingTruncated(const std::string& path);

}  // namespace hil::client
