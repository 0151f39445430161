#pragma once
// One whole message from, and one reply to, a peer of a ZeroMQ ROUTER socket. DEALER
// peers send [identity][header][body]; REQ peers put an empty delimiter before the
// header, which the reply must carry back. The header frame names the channel and the
// protocol (hil/wire/channel_header.h); a message of one frame has none.
#include <cstddef>
#include <cstdint>
#include <span>
#include <zmq.hpp>

namespace hil::net {

struct PeerMessage {
  zmq::message_t id;
  zmq::message_t header;  // empty when the message was one frame
  zmq::message_t body;
  bool req_envelope = false;
  bool extra_frames = false;  // more than a header and a body came (the last one is `body`)
};

// False when nothing arrived (no message waiting, or the socket's receive timeout passed).
bool receiveFromPeer(zmq::socket_t& router, PeerMessage& m, zmq::recv_flags flags);

enum class ReplyStatus {
  kSent,
  kQueueFull,  // the peer is not reading: its high-water mark is reached
  kPeerGone,   // EHOSTUNREACH (the sockets are ROUTER_MANDATORY)
};

// A reply: the routing part, the `header` frame (none when empty), then the body.
ReplyStatus replyToPeer(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                        std::span<const uint8_t> header, const void* data, size_t size);

// A reply in two steps, so that nothing is built for a peer that cannot take it: the
// routing part and the header first (kQueueFull, kPeerGone: nothing was sent), then,
// after kSent, the body, which must follow before anything else is sent on the socket.
ReplyStatus beginReply(zmq::socket_t& router, const void* id, size_t id_size, bool req_envelope,
                       std::span<const uint8_t> header);
void endReply(zmq::socket_t& router, const void* data, size_t size);

}  // namespace hil::net
