#pragma once
// One whole message from, and one reply to, a peer of a ZeroMQ ROUTER socket. DEALER
// peers send [identity][body]; REQ peers put an empty delimiter before the body, which
// the reply must carry back.
#include <cstddef>
#include <zmq.hpp>

namespace hil::net {

struct PeerMessage {
  zmq::message_t id;
  zmq::message_t body;
  bool req_envelope = false;
};

// False when nothing arrived (no message waiting, or the socket's receive timeout passed).
bool receiveFromPeer(zmq::socket_t& router, PeerMessage& m, zmq::recv_flags flags);

enum class ReplyStatus {
  kSent,
  kQueueFull,  // the peer is not reading: its high-water mark is reached
  kPeerGone,   // EHOSTUNREACH (the sockets are ROUTER_MANDATORY)
};

ReplyStatus replyToPeer(zmq::socket_t& router, const zmq::message_t& id, bool req_envelope,
                        const void* data, size_t size);
// The same to a peer identity kept as bytes.
ReplyStatus replyToPeer(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                        const void* data, size_t size);

// A reply in two steps, so that nothing is built for a peer that cannot take it: the
// routing part first (kQueueFull, kPeerGone: nothing was sent), then, after kSent, the
// body, which must follow before anything else is sent on the socket.
ReplyStatus beginReply(zmq::socket_t& router, const zmq::message_t& id, bool req_envelope);
ReplyStatus beginReply(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope);
void endReply(zmq::socket_t& router, const void* data, size_t size);

}  // namespace hil::net
