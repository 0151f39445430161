#include "hilctl/recording_reader.h"

#include <cstring>
#include <stdexcept>
#include <vector>

namespace hil::client {
namespace {

// False at a clean end of file; throws on a varint that never ends.
bool readVarint(std::istream& in, uint64_t& v, bool& partial) {
  v = 0;
  partial = false;
  for (int shift = 0; shift < 64; shift += 7) {
    const int c = in.get();
    if (c == EOF) {
      partial = shift > 0;
      return false;
    }
    v |= static_cast<uint64_t>(c & 0x7f) << shift;
    if (!(c & 0x80)) return true;
  }
  throw std::runtime_error("malformed length prefix");
}

}  // namespace

RecordingReader::RecordingReader(const std::string& path)
    : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error("cannot read recording " + path);
  char magic[8] = {};
  in_.read(magic, 8);
  if (!in_ || std::memcmp(magic, "HILREC1\n", 8) != 0) {
    throw std::runtime_error(path + " is not a hil-emulator recording (no HILREC1 magic)");
  }
  v3::RecordingEntry first;
  if (!next(first) || !first.has_header()) {
    throw std::runtime_error(path + ": the recording has no header");
  }
  header_ = first.header();
  entries_ = 0;
}

bool RecordingReader::next(v3::RecordingEntry& entry) {
  uint64_t size = 0;
  bool partial = false;
  if (!readVarint(in_, size, partial)) {
    truncated_ = partial;
    return false;
  }
  if (size > (64u << 20))
    throw std::runtime_error(path_ + ": an entry claims " + std::to_string(size) + " bytes");
  std::vector<char> buf(size);
  in_.read(buf.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in_.gcount()) != size) {
    truncated_ = true;
    return false;
  }
  if (!entry.ParseFromArray(buf.data(), static_cast<int>(size))) {
    throw std::runtime_error(path_ + ": entry " + std::to_string(entries_ + 1) + " does not parse");
  }
  ++entries_;
  return true;
}

bool recordingTruncated(const std::string& path) {
  RecordingReader r(path);
  v3::RecordingEntry e;
  while (r.next(e)) {
  }
  return r.truncated();
}

}  // namespace hil::client
