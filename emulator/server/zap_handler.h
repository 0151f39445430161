#pragma once
// The ZAP handler (ZeroMQ RFC 27) that admits CURVE clients by their public key: every
// connection to a CURVE endpoint of the daemon is checked against the allow-list; an
// unknown key is refused, counted and logged. It runs on its own thread, because libzmq
// asks it from its I/O threads during the handshake, whatever the clock loop is doing.
#include <atomic>
#include <set>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

namespace hil::emu {

class ZapHandler {
 public:
  // Binds inproc://zeromq.zap.01 on `ctx`: before any CURVE socket binds.
  ZapHandler(zmq::context_t& ctx, const std::vector<std::string>& allowed_z85,
             std::atomic<uint64_t>& refused);
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;

 private:
  void serve();

  zmq::socket_t socket_;
  std::set<std::string> allowed_;
  std::atomic<uint64_t>& refused_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hil::emu
