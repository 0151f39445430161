#include "hil/session/session_channel.h"

#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>

#include "hil/session/request_convert.h"
#include "hil/wire/channel_header.h"

namespace hil::session {
namespace {

// SessionRequest.request_id without parsing the rest: protobuf writes fields in number
// order, so a request's first bytes are field 1's tag (0x08) and its varint. 0 if not.
uint64_t leadingRequestId(const zmq::message_t& body) {
  const auto* p = static_cast<const uint8_t*>(body.data());
  const size_t n = std::min<size_t>(body.size(), 11);
  if (n < 2 || p[0] != 0x08) return 0;
  uint64_t id = 0;
  for (size_t k = 1; k < n; ++k) {
    id |= static_cast<uint64_t>(p[k] & 0x7f) << (7 * (k - 1));
    if ((p[k] & 0x80) == 0) return id;
  }
  return 0;
}

}  // namespace

SessionChannel::SessionChannel(zmq::context_t& ctx, const std::string& endpoint,
                               const net::Security& security, std::string server)
    : socket_(net::makeSocket(ctx, zmq::socket_type::router, net::sessionLimits(), security)),
      server_(std::move(server)),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (wake_fd_ < 0) throw std::runtime_error("session channel: eventfd failed");
  net::bindOrThrow(socket_, endpoint, "session", security);
}

SessionChannel::~SessionChannel() {
  stop();
  ::close(wake_fd_);
}

void SessionChannel::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  done_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SessionChannel::start(SessionHandler& handler) {
  handler_ = &handler;
  thread_ = std::thread([this] { run(); });
}

void SessionChannel::run() {
  // Below the loop in the scheduler: on a busy machine the drives' thread goes first.
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 5);
  net::PeerMessage m;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) == 0) continue;
    if (!net::receiveFromPeer(socket_, m, zmq::recv_flags::dontwait)) continue;
    // Can the peer take a reply? A peer that does not read its replies gets nothing
    // built for it until it does (its queue holds sessionLimits().high_water_mark).
    // A client without the header frame (protocol 2) gets its refusal without one too.
    const auto header =
        m.header.size() == 0 ? std::span<const uint8_t>() : channelHeader(Channel::kSession);
    switch (net::beginReply(socket_, m.id.data(), m.id.size(), m.req_envelope, header)) {
      case net::ReplyStatus::kSent:
        handle(m);
        break;
      case net::ReplyStatus::kQueueFull:
        counters_.replies_dropped.fetch_add(1, std::memory_order_relaxed);
        break;
      case net::ReplyStatus::kPeerGone:
        break;
    }
  }
}

// A message that is not a session request of this protocol, or too big to carry out: the
// typed refusal, and nothing else happens. False when the message may be parsed.
bool SessionChannel::refuseUnchecked(const net::PeerMessage& m) {
  const HeaderCheck h = checkHeader(
      Channel::kSession, {static_cast<const uint8_t*>(m.header.data()), m.header.size()});
  if (h != HeaderCheck::kOk) {
    const WireError e = headerRefusal(Channel::kSession, h, server_);
    setError(job_.reply, e.code, e.message);
  } else if (m.extra_frames) {
    setError(job_.reply, ErrorCode::kMalformed,
             "a session request is two frames: the header and the body");
  } else if (m.body.size() > kMaxSessionRequestBytes) {
    setError(job_.reply, ErrorCode::kResourceExhausted,
             "the request is " + std::to_string(m.body.size()) + " bytes; the session channel " +
                 "carries out requests of at most " + std::to_string(kMaxSessionRequestBytes));
  } else {
    return false;
  }
  counters_.malformed.fetch_add(1, std::memory_order_relaxed);
  return true;
}

// The peer's reply has begun (its identity is sent): exactly one body must follow.
void SessionChannel::handle(const net::PeerMessage& m) {
  job_.request = std::monostate{};
  job_.reply = std::monostate{};
  const zmq::message_t& body = m.body;
  job_.body = {static_cast<const uint8_t*>(body.data()), body.size()};
  uint64_t request_id = 0;
  if (refuseUnchecked(m)) {
    // Refused before parsing; the reply carries the request id the body leads with.
    request_id = leadingRequestId(m.body);
  } else if (!wire_request_.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    setError(job_.reply, ErrorCode::kMalformed, "session message is not a hil.v3.SessionRequest");
  } else {
    request_id = wire_request_.request_id();
    job_.request = fromProto(wire_request_);
    if (std::holds_alternative<std::monostate>(job_.request)) {
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    }
    handler_->prepare(job_);
    if (!waitForLoop()) setError(job_.reply, ErrorCode::kInternal, "the server is stopping");
    handler_->finish(job_);
  }
  wire_reply_.Clear();
  wire_reply_.set_request_id(request_id);
  toProto(job_.reply, &wire_reply_);
  if (wire_reply_.has_error()) {
    const auto code = static_cast<size_t>(wire_reply_.error().code());
    counters_.errors[code < kErrorCodeCount ? code : 0].fetch_add(1, std::memory_order_relaxed);
  }
  const std::string out = wire_reply_.SerializeAsString();
  net::endReply(socket_, out.data(), out.size());
}

bool SessionChannel::waitForLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  posted_ = true;
  done_ = false;
  const uint64_t one = 1;
  (void)::write(wake_fd_, &one, sizeof one);
  done_cv_.wait(lock, [this] { return done_ || stop_; });
  posted_ = false;
  return done_;
}

bool SessionChannel::serveWaiting() {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !posted_ || done_) return false;
  uint64_t count = 0;
  (void)::read(wake_fd_, &count, sizeof count);
  lock.unlock();  // the session thread waits for done_: the job is ours until then
  handler_->execute(job_);
  lock.lock();
  done_ = true;
  lock.unlock();
  done_cv_.notify_one();
  return true;
}

}  // namespace hil::session
