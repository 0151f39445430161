#pragma once
// The session channel's server end (ZeroMQ ROUTER) on a thread of its own, so that no
// client can stall the control loop. The thread receives a request, checks that its
// peer can take a reply (its queue is not full: otherwise nothing is built and the
// request is counted as dropped), parses and prepares it, hands it to the loop thread,
// which carries it out between periods (serveWaiting, within a time budget), then
// finishes and sends the reply: exactly one per request. One request is in hand at a
// time; others wait in the socket's bounded queues.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "hil/emu/server/session_job.h"
#include "hil/emu/server/session_service.h"
#include "hil/net/socket_factory.h"

namespace hil::emu {

class SessionChannel {
 public:
  SessionChannel(zmq::context_t& ctx, const std::string& endpoint,
                 const net::Security& security = {});
  ~SessionChannel();
  zmq::socket_t& socket() { return socket_; }
  const SessionCounters& counters() const { return counters_; }
  // Starts the thread (after any socket monitors are attached).
  void start();
  // Loop thread: carries out the request in hand, if there is one. Returns whether it did.
  bool serveWaiting(SessionService& service);
  // Readable when a request waits for serveWaiting (for a poll while the loop is idle).
  int wakeFd() const { return wake_fd_; }

 private:
  void run();
  void handle(const zmq::message_t& body);
  bool waitForLoop();
  void finish();

  zmq::socket_t socket_;
  SessionCounters counters_;
  int wake_fd_ = -1;
  SessionJob job_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool posted_ = false, done_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace hil::emu
