#include "hil/net/router_peer.h"

namespace hil::net {

bool receiveFromPeer(zmq::socket_t& router, PeerMessage& m, zmq::recv_flags flags) {
  if (!router.recv(m.id, flags)) return false;
  m.body.rebuild();
  m.req_envelope = false;
  bool more = m.id.more();
  for (int part_no = 0; more; ++part_no) {
    zmq::message_t part;
    // The rest of a multipart message has arrived with its first frame.
    if (!router.recv(part, zmq::recv_flags::none)) break;
    more = part.more();
    if (part_no == 0 && part.size() == 0 && more) {
      m.req_envelope = true;
      continue;
    }
    m.body = std::move(part);
  }
  return true;
}

ReplyStatus beginReply(zmq::socket_t& router, const zmq::message_t& id, bool req_envelope) {
  return beginReply(router, id.data(), id.size(), req_envelope);
}

ReplyStatus beginReply(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope) {
  try {
    zmq::message_t to(id, id_size);
    if (!router.send(to, zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
      return ReplyStatus::kQueueFull;
    }
    // The peer's pipe took the first part: the rest of the message cannot fail on it.
    if (req_envelope) {
      router.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    }
    return ReplyStatus::kSent;
  } catch (const zmq::error_t&) {
    return ReplyStatus::kPeerGone;
  }
}

void endReply(zmq::socket_t& router, const void* data, size_t size) {
  (void)router.send(zmq::buffer(data, size), zmq::send_flags::dontwait);
}

ReplyStatus replyToPeer(zmq::socket_t& router, const zmq::message_t& id, bool req_envelope,
                        const void* data, size_t size) {
  return replyToPeer(router, id.data(), id.size(), req_envelope, data, size);
}

ReplyStatus replyToPeer(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                        const void* data, size_t size) {
  const ReplyStatus s = beginReply(router, id, id_size, req_envelope);
  if (s == ReplyStatus::kSent) endReply(router, data, size);
  return s;
}

}  // namespace hil::net
