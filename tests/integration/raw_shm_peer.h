#pragma once
// RawDrivePeer's way of moving bytes over shm://NAME: the first message goes as the connect
// packet (whatever it is: a Hello or raw bytes), its reply comes with the segment over the
// socket, and from then on messages go into the command ring and come from the feedback
// ring, one by one (never the newest only: a test reads every reply).
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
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
    if (!awaitSegment() || !mapping_.get()) {
      ADD_FAILURE() << "no segment to write into: " << refusal();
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
    if (!mapping_.get()) return std::nullopt;  // the Hello was refused: the server closed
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
  std::string refusal() {
    (void)awaitSegment();
    if (refusal_.empty() && answered_ && !mapping_.get()) {
      return "the server refused the Hello (its reply came without a segment) and closed";
    }
    return refusal_;
  }
  //! The server's end of the connection came (it closed it), within `timeout`.
  bool closedByServer(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    const int64_t deadline = drive::monotonicNs() + timeout.count() * 1'000'000;
    while (drive::monotonicNs() < deadline) {
      if (::poll(&p, 1, 10) > 0) {
        uint8_t byte[256];
        const ssize_t n = ::recv(fd_, byte, sizeof byte, MSG_DONTWAIT);
        if (n == 0) return true;
      }
    }
    return false;
  }

 private:
  // The server's answer to the connect packet: the segment and the first reply, or the
  // drive server's refusal without a segment.
  bool awaitSegment() {
    if (answered_) return true;
    if (!connect_sent_ || !refusal_.empty()) return false;
    try {
      long size = 0;
      const int fd = drive::shmAwaitServerPacket(fd_, rx_, size, kTimeout, true, endpoint_);
      if (fd >= 0) mapping_ = drive::ShmMapping::adopt(fd);
      pending_ = static_cast<size_t>(size) - sizeof(drive::ShmConnectHeader);
      answered_ = true;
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
  bool answered_ = false;
  std::string refusal_;
  drive::ShmMapping mapping_;
  drive::ShmCursor cursor_;
  std::optional<size_t> pending_;
  std::vector<uint8_t> rx_;
};

}  // namespace hil::test
