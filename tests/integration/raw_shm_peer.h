#pragma once
// RawDrivePeer's way of moving bytes over shm://NAME: the first message goes as the connect
// packet (whatever it is: a Hello or raw bytes), its reply comes with the segment over the
// socket, and from then on messages go into the command ring and come from the feedback
// ring, one by one (never the newest only: a test reads every reply).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_connect.h"
#include "hil/drive/shm_endpoint.h"
#include "hil/drive/shm_ring.h"
#include "hil/drive/shm_segment.h"

namespace hil::test {

class RawShmPeer {
 public:
  static constexpr std::chrono::milliseconds kTimeout{3000};

  //! Connects and takes the server's greeting (throws on a refusal). The first send must
  //! follow within a second: the server refuses a connection silent for longer.
  explicit RawShmPeer(const std::string& endpoint)
      : endpoint_(endpoint), parsed_(drive::parseShmEndpoint(endpoint)) {
    rx_.resize(sizeof(drive::ShmConnectHeader) + drive::kShmMaxMessage);
    fd_ = drive::shmConnectSocket(parsed_, endpoint_);
    long size = 0;
    (void)drive::shmAwaitServerPacket(fd_, rx_, size, kTimeout, false, endpoint_);
  }
  ~RawShmPeer() {
    mapping_.reset();
    ::close(fd_);
  }
  RawShmPeer(const RawShmPeer&) = delete;
  RawShmPeer& operator=(const RawShmPeer&) = delete;

  void send(std::span<const uint8_t> bytes) {
    if (!connect_sent_) {
      connect_sent_ = true;
      EXPECT_TRUE(drive::shmSendConnectPacket(fd_, bytes))
          << "the connect packet (" << bytes.size() << " bytes) was not sent";
      return;
    }
    if (!awaitSegment()) {
      ADD_FAILURE() << "no segment to write into: " << refusal_;
      return;
    }
    if (bytes.size() > drive::kShmMaxMessage) {
      ADD_FAILURE() << bytes.size() << " bytes do not fit a ring slot";
      return;
    }
    drive::shmWrite(mapping_.get()->to_server, bytes);
  }
  //! The next reply: the one that came with the segment, then the ring's; nullopt when
  //! none comes within kTimeout or the server refused the connection (refusal()).
  std::optional<std::span<const uint8_t>> receive() {
    if (!awaitSegment()) return std::nullopt;
    if (pending_) {
      const size_t n = *pending_;
      pending_.reset();
      return std::span<const uint8_t>(rx_.data() + sizeof(drive::ShmConnectHeader), n);
    }
    drive::ShmRing& ring = mapping_.get()->to_client;
    const int64_t deadline = drive::monotonicNs() + kTimeout.count() * 1'000'000;
    for (;;) {
      const long n = drive::shmRead(ring, cursor_, rx_, false);
      if (n >= 0) return std::span<const uint8_t>(rx_.data(), static_cast<size_t>(n));
      if (drive::monotonicNs() >= deadline) return std::nullopt;
      drive::ShmSpinner sleep_at_once;
      drive::shmWait(ring, cursor_, deadline, sleep_at_once);
    }
  }
  uint64_t skipped() const { return cursor_.skipped; }
  //! Why the server refused the connection (or said nothing); empty while it has not.
  const std::string& refusal() {
    (void)awaitSegment();
    return refusal_;
  }

 private:
  // The server's answer to the connect packet: the segment and the first reply.
  bool awaitSegment() {
    if (mapping_.get()) return true;
    if (!connect_sent_ || !refusal_.empty()) return false;
    try {
      long size = 0;
      mapping_ = drive::ShmMapping::adopt(
          drive::shmAwaitServerPacket(fd_, rx_, size, kTimeout, true, endpoint_));
      pending_ = static_cast<size_t>(size) - sizeof(drive::ShmConnectHeader);
      return true;
    } catch (const std::exception& e) {
      refusal_ = e.what();
      return false;
    }
  }

  std::string endpoint_;
  drive::ShmEndpoint parsed_;
  int fd_ = -1;
  bool connect_sent_ = false;
  std::string refusal_;
  drive::ShmMapping mapping_;
  drive::ShmCursor cursor_;
  std::optional<size_t> pending_;
  std::vector<uint8_t> rx_;
};

}  // namespace hil::test
