#include "hil/net/router_peer.h"

namespace hil::net {

bool receiveFromPeer(zmq::socket_t& router, PeerMessage& m, zmq::recv_flags flags) {
  if (!router.recv(m.id, flags)) return false;
  m.header.rebuild();
  m.body.rebuild();
  m.req_envelope = false;
  m.extra_frames = false;
  // The rest of a multipart message has arrived with its first frame. Each frame goes
  // into a member that is reused: the cycle does not allocate.
  if (!m.id.more() || !router.recv(m.header, zmq::recv_flags::none)) return true;
  if (m.header.size() == 0 && m.header.more()) {
    m.req_envelope = true;
    if (!router.recv(m.header, zmq::recv_flags::none)) return true;
  }
  if (!m.header.more()) {  // one frame: a body without a header
    m.body.swap(m.header);
    return true;
  }
  if (!router.recv(m.body, zmq::recv_flags::none)) return true;
  while (m.body.more()) {
    m.extra_frames = true;
    if (!router.recv(m.body, zmq::recv_flags::none)) break;
  }
  return true;
}

ReplyStatus beginReply(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                       std::span<const uint8_t> header) {
  try {
    zmq::message_t to(id, id_size);
    if (!router.send(to, zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
      return ReplyStatus::kQueueFull;
    }
    // The peer's pipe took the first part: the rest of the message cannot fail on it.
    if (req_envelope) {
      router.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    }
    if (!header.empty()) {
      router.send(zmq::const_buffer(header.data(), header.size()),
                  zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    }
    return ReplyStatus::kSent;
  } catch (const zmq::error_t&) {
    return ReplyStatus::kPeerGone;
  }
}

void endReply(zmq::socket_t& router, const void* data, size_t size) {
  (void)router.send(zmq::buffer(data, size), zmq::send_flags::dontwait);
}

ReplyStatus replyToPeer(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                        std::span<const uint8_t> header, const void* data, size_t size) {
  const ReplyStatus s = beginReply(router, id, id_size, req_envelope, header);
  if (s == ReplyStatus::kSent) endReply(router, data, size);
  return s;
}

}  // namespace hil::net
