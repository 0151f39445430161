#pragma once
// The ZAP handler (ZeroMQ RFC 27) that admits CURVE clients by their public key: every
// connection to a CURVE endpoint of the server (hil-emulator, hil-bridge) is checked against the
// allow-list; an unknown key is refused, counted and logged. A client without CURVE never reaches
// ZAP (libzmq drops it at the greeting); the handler sees those through a socket monitor on each
// endpoint it watches. It runs on its own thread, because libzmq asks it from its I/O threads
// during the handshake, whatever the clock loop is doing.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

namespace hil::net {

class ZapHandler {
 public:
  // Binds inproc://zeromq.zap.01 on `ctx`: before any CURVE socket binds.
  ZapHandler(zmq::context_t& ctx, const std::vector<std::string>& allowed_z85,
             std::atomic<uint64_t>& refused, std::string program = "hil-emulator");
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;
  // Counts and logs handshakes that fail before ZAP on `socket` (from its own thread).
  void watch(zmq::socket_t& socket, const std::string& name);

 private:
  struct Monitor {
    zmq::socket_t pair;
    std::string name;
    std::chrono::steady_clock::time_point logged{};
  };
  void serve();
  void answerRequest();
  void countRefusal(const std::string& mechanism, const std::string& address,
                    const std::string& key);
  void takeNewMonitors();
  void readMonitor(Monitor& m);

  zmq::context_t& ctx_;
  std::string program_;  // starts every log line
  zmq::socket_t socket_;
  std::mutex pending_mutex_;
  std::vector<std::pair<std::string, std::string>> pending_;  // address, name
  std::vector<std::unique_ptr<Monitor>> monitors_;            // the handler's thread only
  int next_monitor_ = 0;
  std::map<std::string, std::chrono::steady_clock::time_point> last_logged_;
  std::set<std::string> allowed_;
  std::atomic<uint64_t>& refused_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hil::net
