#pragma once
// A client's (DEALER's) messages on the drive and session channels: the channel's header
// frame, then the body (hil/wire/channel_header.h); replies come the same way.
#include <cstdint>
#include <span>
#include <string_view>
#include <zmq.hpp>

#include "hil/wire/channel_header.h"

namespace hil::net {

//! Sends `channel`'s header and `body` as one message; false when the socket would block
//! (with dontwait) or has no peer.
bool sendOnChannel(zmq::socket_t& socket, Channel channel, std::span<const uint8_t> body,
                   zmq::send_flags flags = zmq::send_flags::dontwait);

//! The same for a body held as a string (a serialized protobuf message).
inline bool sendOnChannel(zmq::socket_t& socket, Channel channel, std::string_view body,
                          zmq::send_flags flags = zmq::send_flags::dontwait) {
  return sendOnChannel(socket, channel,
                       {reinterpret_cast<const uint8_t*>(body.data()), body.size()}, flags);
}

//! Receives one whole message: its header into `header` (empty when it came as one frame),
//! its last frame into `body`. False when nothing came (flags, the receive timeout).
bool receiveOnChannel(zmq::socket_t& socket, zmq::message_t& header, zmq::message_t& body,
                      zmq::recv_flags flags = zmq::recv_flags::none);

//! What a received header says, for a client of `channel`.
inline HeaderCheck checkReplyHeader(Channel channel, const zmq::message_t& header) {
  return checkHeader(channel, {static_cast<const uint8_t*>(header.data()), header.size()});
}

}  // namespace hil::net
