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
  //! The peer sent no header frame (a client of protocol 2): its replies carry none, so
  //! that it can read the refusal.
  bool headerless = false;
};

//! One whole message as received; its spans stay valid until the next receive.
struct Incoming {
  Peer peer;
  //! The channel header it came with (hil/wire/channel_header.h; empty: none). A transport
  //! that serves the drive channel only (shm://) gives the drive header.
  std::span<const uint8_t> header;
  std::span<const uint8_t> body;
  bool extra_frames = false;  //!< more frames than a header and a body: malformed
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
  //! The server granted `peer` the lease (`held`), or its lease ended, before the reply
  //! that says so is sent. A transport with connections of its own (shm://) keeps only
  //! what holds the lease; ZeroMQ's are the peers' business.
  virtual void onLease(const Peer& /*peer*/, bool /*held*/) {}
};

}  // namespace hil::drive
