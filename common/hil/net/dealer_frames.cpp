#include "hil/net/dealer_frames.h"

namespace hil::net {

bool sendOnChannel(zmq::socket_t& socket, Channel channel, std::span<const uint8_t> body,
                   zmq::send_flags flags) {
  const std::span<const uint8_t> header = channelHeader(channel);
  // The first frame queued means the whole message is: a multipart message is atomic.
  if (!socket.send(zmq::const_buffer(header.data(), header.size()),
                   flags | zmq::send_flags::sndmore)) {
    return false;
  }
  return socket.send(zmq::const_buffer(body.data(), body.size()), flags).has_value();
}

bool receiveOnChannel(zmq::socket_t& socket, zmq::message_t& header, zmq::message_t& body,
                      zmq::recv_flags flags) {
  if (!socket.recv(header, flags)) return false;
  if (!header.more()) {  // one frame: a body without a header
    body.swap(header);
    header.rebuild();
    return true;
  }
  // The rest of a multipart message has arrived with its first frame; a frame beyond the
  // body is dropped (the last one is the body).
  do {
    if (!socket.recv(body, zmq::recv_flags::none)) return false;
  } while (body.more());
  return true;
}

}  // namespace hil::net
