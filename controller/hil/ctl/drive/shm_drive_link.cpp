#include "hil/ctl/drive/shm_drive_link.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hil/ctl/drive/handshake_reply.h"
#include "hil/drive/loop_clock.h"

namespace hil::ctl {
namespace {
constexpr int64_t kSocketCheckNs = 1'000'000;  // how soon the server's death is seen
}

ShmDriveLink::ShmDriveLink(const std::string& endpoint)
    : endpoint_(endpoint), parsed_(drive::parseShmEndpoint(endpoint)) {
  rx_.resize(drive::kShmMaxMessage);
}

ShmDriveLink::~ShmDriveLink() {
  mapping_.reset();
  if (fd_ >= 0) ::close(fd_);
}

void ShmDriveLink::openSocket() {
  socklen_t length = 0;
  const sockaddr_un addr = drive::shmSocketAddress(parsed_.name, length);
  fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), length) != 0) {
    throw std::runtime_error("no drive server at " + endpoint_ + " (" + std::strerror(errno) +
                             "): is hil-emulator or hil-bridge running with --drive " + endpoint_ +
                             "?");
  }
}

HandshakeInfo ShmDriveLink::connect(const std::string& name, std::chrono::milliseconds timeout) {
  if (fd_ < 0) openSocket();
  // The server greets an admitted peer before the peer sends anything, or refuses it
  // (another user, too many peers): a refusal never races the connect packet.
  (void)awaitServerPacket(timeout, false);
  HelloInfo hello;
  hello.client_name = name;
  const drive::ShmConnectHeader h{drive::kShmMagic, drive::kShmTransportVersion, 0};
  if (!drive::shmSendPacket(fd_, {reinterpret_cast<const uint8_t*>(&h), sizeof h},
                            codec_.encodeHello(hello), -1)) {
    throw std::runtime_error("drive endpoint " + endpoint_ + " closed the connection");
  }
  // The reply to the Hello comes with the segment, not through the ring (where realtime
  // feedback could overwrite it before this reads it).
  mapping_ = drive::ShmMapping::adopt(awaitServerPacket(timeout, true));
  try {
    return decodeHandshake(packet_size_ - static_cast<long>(sizeof h));
  } catch (...) {
    goodbye();  // the lease may have been granted: every way out but the handshake ends it
    throw;
  }
}

// One packet from the server: its greeting, or the segment's fd (`segment`); a refusal
// throws with the server's reason.
int ShmDriveLink::awaitServerPacket(std::chrono::milliseconds timeout, bool segment) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
    throw std::runtime_error("no answer from the drive endpoint " + endpoint_ + " within " +
                             std::to_string(timeout.count()) + " ms");
  }
  int fd = -1;
  const long n = drive::shmReceivePacket(fd_, rx_, fd);
  packet_size_ = n;
  drive::ShmConnectHeader h{};
  if (n >= static_cast<long>(sizeof h)) std::memcpy(&h, rx_.data(), sizeof h);
  const bool expected = h.magic == drive::kShmMagic && (h.refused != 0 || (fd >= 0) == segment);
  if (!expected || h.refused != 0) {
    if (fd >= 0) ::close(fd);
    if (!expected) {
      throw std::runtime_error(
          "drive endpoint " + endpoint_ +
          (n <= 0 ? " closed the connection" : " answered with something else"));
    }
    throw std::runtime_error(
        "drive endpoint " + endpoint_ + " refused the connection: " +
        std::string(reinterpret_cast<const char*>(rx_.data()) + sizeof h, n - sizeof h));
  }
  return fd;
}

HandshakeInfo ShmDriveLink::decodeHandshake(long n) {
  const HandshakeInfo& handshake = readHandshakeReply(
      codec_, rx_.data() + sizeof(drive::ShmConnectHeader), static_cast<size_t>(std::max(0L, n)),
      scratch_handshake_, scratch_feedback_);
  drain_backlog_ = handshake.timing_mode == TimingMode::kRealtime;
  return handshake;
}

bool ShmDriveLink::serverGone() {
  if (gone_) return true;
  char byte = 0;
  const ssize_t n = ::recv(fd_, &byte, 1, MSG_DONTWAIT);
  gone_ = n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
  return gone_;
}

long ShmDriveLink::next(std::chrono::milliseconds timeout, bool newest) {
  drive::ShmRing& ring = mapping_.get()->to_client;
  const int64_t deadline = drive::monotonicNs() + timeout.count() * 1'000'000;
  for (;;) {
    const long n = drive::shmRead(ring, cursor_, rx_, newest);
    if (n >= 0) return n;
    const int64_t now = drive::monotonicNs();
    if (now >= deadline || serverGone()) return -1;
    // A millisecond asleep at most: the server's death wakes no futex, its socket says it.
    drive::shmWait(ring, cursor_, std::min(deadline, now + kSocketCheckNs), parsed_.spin_ns);
  }
}

ReceiveStatus ShmDriveLink::receive(DriveFeedbackFrame& feedback, WireError& error,
                                    std::chrono::milliseconds timeout) {
  const long n = next(timeout, drain_backlog_);
  if (n < 0) {
    if (!gone_) return ReceiveStatus::kTimeout;
    error = {ErrorCode::kNotConnected, "the drive server at " + endpoint_ +
                                           " closed the connection (it exited or was killed)"};
    return ReceiveStatus::kError;
  }
  switch (codec_.decodeEmulatorMessage(rx_.data(), static_cast<size_t>(n), feedback,
                                       scratch_handshake_, error)) {
    case EmulatorMessageKind::kFeedback:
      return ReceiveStatus::kFeedback;
    case EmulatorMessageKind::kHandshake:
      error = {ErrorCode::kUnknownMessage, "unexpected handshake in the cycle"};
      return ReceiveStatus::kError;
    default:
      return ReceiveStatus::kError;
  }
}

bool ShmDriveLink::send(const DriveCommandFrame& command) {
  if (!mapping_.get() || gone_) return false;
  drive::shmWrite(mapping_.get()->to_server, codec_.encodeCommand(command));
  return true;
}

void ShmDriveLink::goodbye() {
  if (!mapping_.get()) return;
  drive::shmWrite(mapping_.get()->to_server, codec_.encodeGoodbye());
}

}  // namespace hil::ctl
