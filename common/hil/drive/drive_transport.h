#pragma once
// How a drive server's messages travel: whole messages from peers in, replies out. The
// server's logic (DriveServer) knows peers only by the address the transport gives
// them, so that ZeroMQ (ZmqDriveTransport) is one transport and another (shared memory,
// a test's in-process queue) can take its place.
#include <cstddef>
#include <cstdint>
#include <span>

namespace hil::drive {

//! Who a message came from, and where its reply goes.
struct Peer {
  std::span<const uint8_t> id;  //!< the transport's address of the peer (at most 256 bytes)
  bool req_envelope = false;    //!< the transport's routing detail, carried back with replies
};

//! One whole message as received; its spans stay valid until the next receive.
struct Incoming {
  Peer peer;
  std::span<const uint8_t> body;
};

enum class SendStatus {
  kSent,
  kQueueFull,  //!< the peer does not read: the reply is dropped, the peer keeps its lease
  kPeerGone,   //!< the peer has gone away
};

class DriveTransport {
 public:
  virtual ~DriveTransport() = default;
  //! The next message, if one waits; with `block`, waits up to the transport's own
  //! timeout for it. False when none came.
  virtual bool receive(Incoming& message, bool block) = 0;
  virtual SendStatus send(const Peer& to, std::span<const uint8_t> bytes) = 0;
};

}  // namespace hil::drive
