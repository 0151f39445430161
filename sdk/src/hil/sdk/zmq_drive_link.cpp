#include "hil/sdk/zmq_drive_link.h"

#include <algorithm>
#include <stdexcept>

#include "hil_arm/errors.h"

#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/sdk/handshake_reply.h"

namespace hil::sdk {

ZmqDriveLink::ZmqDriveLink(zmq::context_t& ctx, const std::string& endpoint,
                           const net::Security& security)
    : endpoint_(endpoint),
      socket_(net::makeSocket(ctx, zmq::socket_type::dealer, net::driveLimits(), security)),
      handshake_watch_(ctx, socket_, security.client.has_value()) {
  try {
    net::connectOrThrow(socket_, endpoint, "drive");
  } catch (const std::invalid_argument& e) {
    throw hil_arm::NetworkException(e.what());
  }
}

HandshakeInfo ZmqDriveLink::connect(const std::string& name, std::chrono::milliseconds timeout) {
  return helloRetryingLease(
      timeout, [&](std::chrono::milliseconds left) { return hello(name, left, timeout); });
}

HandshakeInfo ZmqDriveLink::hello(const std::string& name, std::chrono::milliseconds left_at_start,
                                  std::chrono::milliseconds timeout) {
  HelloInfo hello;
  hello.client_name = name;
  const auto bytes = codec_.encodeHello(hello);
  // A connection ended by a failed security handshake leaves the socket without a pipe
  // (libzmq does not retry a protocol error): wait for room within the timeout, so that
  // the timeout can say why.
  const auto start = std::chrono::steady_clock::now();
  zmq::pollitem_t writable{socket_.handle(), 0, ZMQ_POLLOUT, 0};
  if (zmq::poll(&writable, 1, left_at_start) == 0 ||
      !net::sendOnChannel(socket_, Channel::kDrive, bytes)) {
    throwNoHandshake(timeout);
  }
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      left_at_start - (std::chrono::steady_clock::now() - start));
  // From the Hello on, the drive interface may have granted the lease: every way out but
  // the handshake ends it (a Goodbye from a controller without the lease is ignored).
  try {
    return awaitHandshake(std::max(left, std::chrono::milliseconds(0)), timeout);
  } catch (...) {
    goodbye();
    throw;
  }
}

void ZmqDriveLink::throwNoHandshake(std::chrono::milliseconds timeout) {
  const std::string why = handshake_watch_.explain();
  const std::string text = "no handshake from the drive endpoint " + endpoint_ + " within " +
                           std::to_string(timeout.count()) + " ms" +
                           (why.empty() ? std::string() : ": " + why);
  if (!why.empty()) throw hil_arm::CurveRefused(text);  // the security handshake failed
  throw hil_arm::HandshakeTimeout(text);
}

HandshakeInfo ZmqDriveLink::awaitHandshake(std::chrono::milliseconds left,
                                           std::chrono::milliseconds timeout) {
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, left) == 0) throwNoHandshake(timeout);
  if (!net::receiveOnChannel(socket_, header_, msg_)) {
    throw hil_arm::NetworkException("drive receive from " + endpoint_ + " failed");
  }
  if (const HeaderCheck h = net::checkReplyHeader(Channel::kDrive, header_);
      h != HeaderCheck::kOk) {
    const std::string text = replyHeaderProblem(Channel::kDrive, h, endpoint_);
    if (h == HeaderCheck::kOtherChannel) throw hil_arm::WrongChannel(text);
    throw hil_arm::IncompatibleVersion(text);
  }
  const HandshakeInfo& handshake =
      readHandshakeReply(codec_, static_cast<const uint8_t*>(msg_.data()), msg_.size(),
                         scratch_handshake_, scratch_feedback_);
  drain_backlog_ = handshake.timing_mode == TimingMode::kRealtime;
  return handshake;
}

ReceiveStatus ZmqDriveLink::receive(DriveFeedbackFrame& feedback, WireError& error,
                                    std::chrono::milliseconds timeout) {
  // A blocking receive with a timeout costs fewer system calls per cycle than a poll
  // followed by a receive.
  if (timeout != receive_timeout_) {
    socket_.set(zmq::sockopt::rcvtimeo, static_cast<int>(timeout.count()));
    receive_timeout_ = timeout;
  }
  if (!net::receiveOnChannel(socket_, header_, msg_)) return ReceiveStatus::kTimeout;
  for (;;) {
    const ReceiveStatus s = decode(feedback, error);
    if (s != ReceiveStatus::kFeedback) return s;
    // Lockstep never queues more than one frame; skip the extra look there.
    if (!drain_backlog_ ||
        !net::receiveOnChannel(socket_, header_, msg_, zmq::recv_flags::dontwait)) {
      return s;
    }
    ++skipped_;
  }
}

ReceiveStatus ZmqDriveLink::decode(DriveFeedbackFrame& feedback, WireError& error) {
  if (net::checkReplyHeader(Channel::kDrive, header_) != HeaderCheck::kOk) {
    error = {ErrorCode::kWrongChannel, "a message without the drive channel's header"};
    return ReceiveStatus::kError;
  }
  switch (
      codec_.decodeEmulatorMessage(msg_.data(), msg_.size(), feedback, scratch_handshake_, error)) {
    case EmulatorMessageKind::kFeedback:
      return ReceiveStatus::kFeedback;
    case EmulatorMessageKind::kError:
    case EmulatorMessageKind::kInvalid:
      return ReceiveStatus::kError;
    case EmulatorMessageKind::kHandshake:
      error = {ErrorCode::kUnknownMessage, "unexpected handshake in the cycle"};
      return ReceiveStatus::kError;
  }
  return ReceiveStatus::kError;
}

bool ZmqDriveLink::send(const DriveCommandFrame& command) {
  return net::sendOnChannel(socket_, Channel::kDrive, codec_.encodeCommand(command));
}

}  // namespace hil::sdk

namespace hil::sdk {

void ZmqDriveLink::goodbye() {
  (void)net::sendOnChannel(socket_, Channel::kDrive, codec_.encodeGoodbye());
  // LINGER 0 would drop this last message when the process exits right after; a short,
  // bounded linger lets it (and the disable command before it) reach the drive.
  socket_.set(zmq::sockopt::linger, 200);
}

}  // namespace hil::sdk
