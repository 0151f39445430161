#include "hil/net/handshake_watch.h"

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace hil::net {

HandshakeWatch::HandshakeWatch(zmq::context_t& ctx, zmq::socket_t& socket, bool curve)
    : pair_(ctx, zmq::socket_type::pair), curve_(curve) {
  static std::atomic<uint64_t> next{0};
  const std::string address = "inproc://hil-handshake-watch-" + std::to_string(next++);
  if (zmq_socket_monitor(socket.handle(), address.c_str(),
                         ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_AUTH |
                             ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) != 0) {
    throw std::runtime_error("cannot monitor a client socket's handshake");
  }
  pair_.set(zmq::sockopt::linger, 0);
  pair_.connect(address);
}

// A monitor event: [uint16 event, uint32 value][endpoint].
std::string HandshakeWatch::explain() {
  if (!pair_) return {};
  zmq::message_t event, endpoint;
  while (pair_.recv(event, zmq::recv_flags::dontwait)) {
    if (event.more()) (void)pair_.recv(endpoint);
    if (event.size() < 6) continue;
    uint16_t id = 0;
    uint32_t value = 0;
    std::memcpy(&id, event.data(), 2);
    std::memcpy(&value, static_cast<const uint8_t*>(event.data()) + 2, 4);
    // Without keys a handshake can only fail on the mechanism: the mismatch is reported as
    // such, or (when the daemon hangs up first) as a failure without detail.
    if (!curve_) {
      seen_ =
          "the daemon requires CURVE: give --curve-key (your key pair) and "
          "--server-key (its public key)";
    } else if (id == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL &&
               value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
      seen_ = "the daemon does not use CURVE: connect without --curve-key and --server-key";
    } else if (id == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) {
      seen_ = "the daemon refused your CURVE key (not on its --allow list)";
    } else if (seen_.empty()) {
      seen_ = "the security handshake with the daemon failed (a wrong --server-key?)";
    }
  }
  return seen_;
}

}  // namespace hil::net
