#include "hil/emu/server/recorder.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hil::emu {

void Recorder::open(const std::string& path, std::span<const uint8_t> header) {
  close();
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot create recording " + path + ": " + std::strerror(errno));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  path_ = path;
  error_.clear();
  entries_ = bytes_ = 0;
  if (std::fwrite(kRecordingMagic, 1, 8, file_) != 8) {
    close();
    throw std::runtime_error("cannot write recording " + path);
  }
  bytes_ = 8;
  if (!write(header)) throw std::runtime_error("cannot write recording " + path + ": " + error_);
  std::fflush(file_);
  last_flush_ = std::chrono::steady_clock::now();
}

bool Recorder::write(std::span<const uint8_t> entry) {
  if (!file_) return false;
  uint8_t varint[10];
  const size_t n = putVarint(entry.size(), varint);
  if (std::fwrite(varint, 1, n, file_) != n ||
      std::fwrite(entry.data(), 1, entry.size(), file_) != entry.size()) {
    error_ = std::string("write failed: ") + std::strerror(errno);
    std::fclose(file_);
    file_ = nullptr;
    return false;
  }
  ++entries_;
  bytes_ += n + entry.size();
  dirty_ = true;
  flushIfDue();
  return true;
}

void Recorder::flushIfDue() {
  if (!file_ || !dirty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ < std::chrono::milliseconds(500)) return;
  std::fflush(file_);
  last_flush_ = now;
  dirty_ = false;
}

void Recorder::close() {
  if (!file_) return;
  std::fflush(file_);
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace hil::emu
