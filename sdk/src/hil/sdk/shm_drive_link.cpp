#include "hil/sdk/shm_drive_link.h"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_connect.h"
#include "hil/sdk/handshake_reply.h"

namespace hil::sdk {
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

HandshakeInfo ShmDriveLink::connect(const std::string& name, std::chrono::milliseconds timeout) {
  return helloRetryingLease(timeout,
                            [&](std::chrono::milliseconds left) { return hello(name, left); });
}

HandshakeInfo ShmDriveLink::hello(const std::string& name, std::chrono::milliseconds timeout) {
  // A refused Hello ends the connection (the server closes it): each try connects anew.
  if (fd_ >= 0) ::close(fd_);
  fd_ = drive::shmConnectSocket(parsed_, endpoint_);
  // The server greets an admitted peer before the peer sends anything, or refuses it
  // (another user, too many peers): a refusal never races the connect packet.
  long size = 0;
  (void)drive::shmAwaitServerPacket(fd_, rx_, size, timeout, false, endpoint_);
  HelloInfo hello;
  hello.client_name = name;
  if (!drive::shmSendConnectPacket(fd_, codec_.encodeHello(hello))) {
    throw hil_arm::ConnectionClosed("drive endpoint " + endpoint_ + " closed the connection");
  }
  // The reply to the Hello comes with the segment, not through the ring (where realtime
  // feedback could overwrite it before this reads it); a refusal comes without one.
  const int segment = drive::shmAwaitServerPacket(fd_, rx_, size, timeout, true, endpoint_);
  if (segment >= 0) mapping_ = drive::ShmMapping::adopt(segment);
  try {
    return decodeHandshake(size - static_cast<long>(sizeof(drive::ShmConnectHeader)));
  } catch (...) {
    goodbye();  // the lease may have been granted: every way out but the handshake ends it
    throw;
  }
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

// At most once per kSocketCheckNs (a wait never sleeps longer): asked before every wait,
// the socket cost a recv system call in every cycle.
bool ShmDriveLink::socketSaysGone(int64_t now) {
  if (now - socket_checked_ns_ < kSocketCheckNs) return gone_;
  socket_checked_ns_ = now;
  return serverGone();
}

long ShmDriveLink::next(std::chrono::milliseconds timeout, bool newest) {
  drive::ShmRing& ring = mapping_.get()->to_client;
  const int64_t deadline = drive::monotonicNs() + timeout.count() * 1'000'000;
  for (;;) {
    const long n = drive::shmRead(ring, cursor_, rx_, newest);
    if (n >= 0) return n;
    const int64_t now = drive::monotonicNs();
    if (now >= deadline || socketSaysGone(now)) return -1;
    // A millisecond asleep at most: the server's death wakes no futex, its socket says it.
    drive::shmWait(ring, cursor_, std::min(deadline, now + kSocketCheckNs), spinner_);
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

}  // namespace hil::sdk
