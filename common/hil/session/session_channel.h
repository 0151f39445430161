#pragma once
// The session channel's server end (ZeroMQ ROUTER) on a thread of its own, shared by
// hil-emulator and hil-bridge, so that no client can stall the control loop. The thread
// receives a request, checks that its peer can take a reply (its queue is not full:
// otherwise nothing is built and the request is counted as dropped), parses it and lets
// the handler prepare it, hands it to the loop thread, which carries it out between
// periods (serveWaiting, within a time budget), then lets the handler finish the reply
// and sends it: exactly one per request. One request is in hand at a time; others wait
// in the socket's bounded queues. What the requests do is the handler's (SessionHandler).
// Before anything is parsed the header frame is checked (hil/wire/channel_header.h): a
// drive message is refused WRONG_CHANNEL, one bigger than kMaxSessionRequestBytes
// RESOURCE_EXHAUSTED, and neither reaches the handler.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "hil/net/router_peer.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_requests.h"
#include "hil/v3/session.pb.h"
#include "hil/wire/error_code.h"

namespace hil::session {

//! The largest request the channel carries out (a 100000-sample wrench table is 4 MB).
//! Bigger ones, up to the socket's hard limit (sessionLimits()), get RESOURCE_EXHAUSTED;
//! beyond that ZeroMQ ends the connection before the message is whole.
inline constexpr size_t kMaxSessionRequestBytes = 5 << 20;

// What the session channel counts (written by its thread, read for status).
struct SessionCounters {
  std::atomic<uint64_t> malformed{0};
  std::atomic<uint64_t> replies_dropped{0};  // the peer was not reading: nothing was built
  std::array<std::atomic<uint64_t>, kErrorCodeCount> errors{};
};

// The request in hand and its reply.
struct SessionExchange {
  Request request;
  Reply reply;
  std::span<const uint8_t> body;  // the request as received (for a recording)
};

// What a server does with the session requests. prepare and finish run on the session
// thread (the expensive translations, off the loop), execute on the loop thread. The
// channel hands them one request at a time, so a handler may keep per-request scratch.
class SessionHandler {
 public:
  virtual ~SessionHandler() = default;
  virtual void prepare(SessionExchange&) {}
  virtual void execute(SessionExchange& x) = 0;
  virtual void finish(SessionExchange&) {}
};

// Sets the reply's typed error.
inline void setError(Reply& reply, ErrorCode code, const std::string& message) {
  reply = WireError{code, message};
}

class SessionChannel {
 public:
  //! `server` names this side in refusals ("hil-emulator", "hil-bridge").
  SessionChannel(zmq::context_t& ctx, const std::string& endpoint,
                 const net::Security& security = {}, std::string server = "hil-emulator");
  ~SessionChannel();
  zmq::socket_t& socket() { return socket_; }
  const SessionCounters& counters() const { return counters_; }
  // Starts the thread (after any socket monitors are attached); `handler` outlives it.
  void start(SessionHandler& handler);
  // Ends the thread (a request in hand is answered "the server is stopping"); the
  // destructor does it too. After it the handler is no longer called.
  void stop();
  // Loop thread: carries out the request in hand, if there is one. Returns whether it did.
  bool serveWaiting();
  // Readable when a request waits for serveWaiting (for a poll while the loop is idle).
  int wakeFd() const { return wake_fd_; }

 private:
  void run();
  void handle(const net::PeerMessage& m);
  bool refuseUnchecked(const net::PeerMessage& m);
  bool waitForLoop();

  zmq::socket_t socket_;
  std::string server_;
  SessionCounters counters_;
  int wake_fd_ = -1;
  SessionHandler* handler_ = nullptr;
  SessionExchange job_;
  v3::SessionRequest wire_request_;  // the request in hand as received, and its reply
  v3::SessionReply wire_reply_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool posted_ = false, done_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace hil::session
