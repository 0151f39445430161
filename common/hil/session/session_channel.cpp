#include "hil/session/session_channel.h"

#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <stdexcept>

#include "hil/net/router_peer.h"

namespace hil::session {

void setError(v1::SessionReply& r, ErrorCode code, const std::string& message) {
  r.mutable_error()->set_code(static_cast<v1::ErrorCode>(code));
  r.mutable_error()->set_message(message);
}

SessionChannel::SessionChannel(zmq::context_t& ctx, const std::string& endpoint,
                               const net::Security& security)
    : socket_(net::makeSocket(ctx, zmq::socket_type::router, net::sessionLimits(), security)),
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
    switch (net::beginReply(socket_, m.id, m.req_envelope)) {
      case net::ReplyStatus::kSent:
        handle(m.body);
        break;
      case net::ReplyStatus::kQueueFull:
        counters_.replies_dropped.fetch_add(1, std::memory_order_relaxed);
        break;
      case net::ReplyStatus::kPeerGone:
        break;
    }
  }
}

// The peer's reply has begun (its identity is sent): exactly one body must follow.
void SessionChannel::handle(const zmq::message_t& body) {
  job_.request.Clear();
  job_.reply.Clear();
  job_.body = {static_cast<const uint8_t*>(body.data()), body.size()};
  if (!job_.request.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    setError(job_.reply, ErrorCode::kMalformed, "session message is not a hil.v1.SessionRequest");
  } else {
    job_.reply.set_request_id(job_.request.request_id());
    if (job_.request.request_case() == v1::SessionRequest::REQUEST_NOT_SET) {
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    }
    handler_->prepare(job_);
    if (!waitForLoop()) setError(job_.reply, ErrorCode::kInternal, "the server is stopping");
    handler_->finish(job_);
  }
  if (job_.reply.has_error()) {
    const auto code = static_cast<size_t>(job_.reply.error().code());
    counters_.errors[code < kErrorCodeCount ? code : 0].fetch_add(1, std::memory_order_relaxed);
  }
  const std::string out = job_.reply.SerializeAsString();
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
