#include "hil/emu/server/recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace hil::emu {

std::string recordingPartPath(const std::string& path, uint32_t part) {
  if (part == 0) return path;
  const std::filesystem::path p(path);
  const std::string k = std::to_string(part);
  if (!p.has_extension()) return path + "." + k;
  return (p.parent_path() / (p.stem().string() + "." + k + p.extension().string())).string();
}

void Recorder::open(const std::string& path, PartStart start, RecordingLimits limits,
                    PartState state) {
  close();
  path_ = path;
  start_ = std::move(start);
  state_ = std::move(state);
  limits_ = limits;
  part_ = 0;
  entries_ = bytes_ = 0;
  stop_reason_.clear();
  stopped_ = failed_ = false;
  if (!buffer_) buffer_ = std::make_unique<uint8_t[]>(kBufferBytes);
  openPart();
}

// A part: the magic, then the entries that make it readable (and replayable) alone.
void Recorder::openPart() {
  const std::string p = partPath();
  fd_ = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot create recording " + p + ": " + std::strerror(errno));
  durable_ = buffered_ = 0;
  std::memcpy(buffer_.get(), kRecordingMagic, 8);
  buffered_ = part_bytes_ = 8;
  bytes_ += 8;
  part_entries_ = 0;
  bool ok = true;
  for (const std::string& e : start_(part_)) {
    ok = append({reinterpret_cast<const uint8_t*>(e.data()), e.size()});
    if (!ok) break;
  }
  if (ok && state_) (void)append(state_(part_));
  if (fd_ < 0 || !flush()) {
    stopped_ = false;  // the caller hears of it
    throw std::runtime_error("cannot write recording " + p + ": " + stop_reason_);
  }
  part_entries_ = 0;
}

bool Recorder::write(std::span<const uint8_t> entry) {
  if (fd_ < 0) return false;
  const uint64_t size = entry.size() + 10;  // at most: the entry and its length prefix
  if (limits_.max_part_bytes > 0 && part_entries_ > 0 &&
      part_bytes_ + size > limits_.max_part_bytes && !nextPart()) {
    return false;
  }
  if (!append(entry)) return false;
  ++part_entries_;
  flushIfDue();
  return true;
}

bool Recorder::append(std::span<const uint8_t> entry) {
  uint8_t varint[10];
  const size_t n = putVarint(entry.size(), varint);
  const size_t size = n + entry.size();
  if (buffered_ + size > kBufferBytes && !flush()) return false;
  if (size > kBufferBytes) {  // a header with a large config: straight out
    if (!writeOut(varint, n) || !writeOut(entry.data(), entry.size())) return false;
    durable_ += size;
  } else {
    std::memcpy(buffer_.get() + buffered_, varint, n);
    std::memcpy(buffer_.get() + buffered_ + n, entry.data(), entry.size());
    buffered_ += size;
  }
  part_bytes_ += size;
  bytes_ += size;
  ++entries_;
  return true;
}

// The size limit: the next part, or the end of the recording without rotation.
bool Recorder::nextPart() {
  if (!flush()) return false;
  ::close(fd_);
  fd_ = -1;
  if (!limits_.rotate) {
    stop_reason_ = "size limit of " + std::to_string(limits_.max_part_bytes) + " bytes reached";
    stopped_ = true;
    return false;
  }
  ++part_;
  if (limits_.keep_parts > 0 && part_ >= limits_.keep_parts) {
    std::error_code ec;  // already gone is fine
    std::filesystem::remove(recordingPartPath(path_, part_ - limits_.keep_parts), ec);
  }
  try {
    openPart();
  } catch (const std::exception& e) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    stop_reason_ = e.what();
    stopped_ = true;
    return false;
  }
  return true;
}

bool Recorder::flush() {
  if (fd_ < 0) return false;
  if (buffered_ == 0) return true;
  if (!writeOut(buffer_.get(), buffered_)) return false;
  durable_ += buffered_;
  buffered_ = 0;
  last_flush_ = std::chrono::steady_clock::now();
  return true;
}

bool Recorder::writeOut(const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = write_fn_ ? write_fn_(fd_, data, size) : ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      fail(std::string("write failed: ") + std::strerror(n < 0 ? errno : ENOSPC));
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// Back to the last whole entry on disk, then closed: what was written before stays
// readable to its end.
void Recorder::fail(const std::string& reason) {
  stop_reason_ = reason + " (" + partPath() + ", " + std::to_string(durable_) + " bytes kept)";
  stopped_ = failed_ = true;
  if (fd_ >= 0) {
    (void)::ftruncate(fd_, static_cast<off_t>(durable_));
    ::close(fd_);
  }
  fd_ = -1;
  buffered_ = 0;
}

void Recorder::flushIfDue() {
  if (fd_ < 0 || buffered_ == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ < std::chrono::milliseconds(500)) return;
  (void)flush();
}

void Recorder::close() {
  if (fd_ < 0) return;
  if (!flush()) return;  // failed: closed, and the reason kept
  ::close(fd_);
  fd_ = -1;
}

}  // namespace hil::emu
