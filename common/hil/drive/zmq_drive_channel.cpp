#include "hil/drive/zmq_drive_channel.h"

#include "hil/wire/channel_header.h"

namespace hil::drive {

ZmqDriveTransport::ZmqDriveTransport(zmq::context_t& ctx, const std::string& endpoint,
                                     const net::Security& security)
    : socket_(net::makeSocket(ctx, zmq::socket_type::router, net::driveLimits(), security)),
      endpoint_(endpoint) {
  net::bindOrThrow(socket_, endpoint, "drive", security);
}

bool ZmqDriveTransport::receive(Incoming& m, bool block) {
  const auto flags = block ? zmq::recv_flags::none : zmq::recv_flags::dontwait;
  if (!net::receiveFromPeer(socket_, incoming_, flags)) return false;
  m.peer = {{static_cast<const uint8_t*>(incoming_.id.data()), incoming_.id.size()},
            incoming_.req_envelope,
            incoming_.header.size() == 0};
  m.header = {static_cast<const uint8_t*>(incoming_.header.data()), incoming_.header.size()};
  m.body = {static_cast<const uint8_t*>(incoming_.body.data()), incoming_.body.size()};
  m.extra_frames = incoming_.extra_frames;
  return true;
}

SendStatus ZmqDriveTransport::send(const Peer& to, std::span<const uint8_t> bytes) {
  const auto header = to.headerless ? std::span<const uint8_t>() : channelHeader(Channel::kDrive);
  switch (net::replyToPeer(socket_, to.id.data(), to.id.size(), to.req_envelope, header,
                           bytes.data(), bytes.size())) {
    case net::ReplyStatus::kSent:
      return SendStatus::kSent;
    case net::ReplyStatus::kQueueFull:
      return SendStatus::kQueueFull;
    case net::ReplyStatus::kPeerGone:
      break;
  }
  return SendStatus::kPeerGone;
}

}  // namespace hil::drive
