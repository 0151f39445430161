#pragma once
// Why a client's connection never carries a reply, when the reason is the security
// handshake: a ZeroMQ socket monitor on the client socket (libzmq 4.3's stable
// ZMQ_EVENT_HANDSHAKE_FAILED_* events). A client without CURVE keys against a daemon that
// requires CURVE fails the ZMTP greeting with a mechanism mismatch on its own side, so
// it learns "the daemon requires CURVE" without keys and without a second socket on the
// daemon; a key the daemon's allow-list refuses shows as an authentication failure.
#include <string>
#include <zmq.hpp>

namespace hil::net {

class HandshakeWatch {
 public:
  HandshakeWatch() = default;
  // Monitors `socket` (call before it connects); `curve`: whether it offers CURVE.
  HandshakeWatch(zmq::context_t& ctx, zmq::socket_t& socket, bool curve);
  // The handshake failures seen so far, as advice for a timeout message ("" for none).
  std::string explain();

 private:
  zmq::socket_t pair_;
  bool curve_ = false;
  std::string seen_;
};

}  // namespace hil::net
