#include "hil/emu/server/session_channel.h"

#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>

#include "hil/net/router_peer.h"

namespace hil::emu {
namespace {

void setError(v1::SessionReply& r, ErrorCode code, const std::string& message) {
  r.mutable_error()->set_code(static_cast<v1::ErrorCode>(code));
  r.mutable_error()->set_message(message);
}

bool finiteWithin(const v1::Vector3& v, double limit) {
  for (double c : {v.x(), v.y(), v.z()}) {
    if (!std::isfinite(c) || std::abs(c) > limit) return false;
  }
  return true;
}

bool shapeOf(v1::WrenchProfile::Shape s, WrenchProfile::Shape& out) {
  switch (s) {
    case v1::WrenchProfile::SHAPE_NONE:
      return out = WrenchProfile::Shape::kNone, true;
    case v1::WrenchProfile::SHAPE_CONSTANT:
      return out = WrenchProfile::Shape::kConstant, true;
    case v1::WrenchProfile::SHAPE_SINUSOID:
      return out = WrenchProfile::Shape::kSinusoid, true;
    case v1::WrenchProfile::SHAPE_SQUARE:
      return out = WrenchProfile::Shape::kSquare, true;
    case v1::WrenchProfile::SHAPE_STEPS:
      return out = WrenchProfile::Shape::kSteps, true;
    case v1::WrenchProfile::SHAPE_TABLE:
      return out = WrenchProfile::Shape::kTable, true;
    default:
      return false;
  }
}

// The table of a wrench, checked as it is translated (up to 100000 samples: off the loop).
bool tableOf(const v1::WrenchProfile& p, WrenchProfile& w, WireError& e) {
  if (p.table_size() < 1 || p.table_size() > 100'000) {
    e = {ErrorCode::kOutOfRange, "a table wrench needs 1 to 100000 samples"};
    return false;
  }
  w.table.reserve(static_cast<size_t>(p.table_size()));
  for (const auto& s : p.table()) {
    const int64_t t = std::isfinite(s.t_s()) && s.t_s() >= 0.0 && s.t_s() < 1e6
                          ? std::llround(s.t_s() * 1e9)
                          : -1;
    if (t < 0 || (!w.table.empty() && t <= w.table.back().t_ns) ||
        !finiteWithin(s.force_n(), 1000.0)) {
      e = {ErrorCode::kOutOfRange,
           "table wrench sample " + std::to_string(w.table.size() + 1) +
               ": times must be finite, >= 0 and increasing, forces finite within +-1000 N"};
      return false;
    }
    w.table.push_back({t, {s.force_n().x(), s.force_n().y(), s.force_n().z()}});
  }
  return true;
}

// A wrench request in plain form, checked in everything that does not depend on the
// robot (its link count is checked on the loop thread).
bool wrenchOf(const v1::WrenchProfile& p, WrenchProfile& w, WireError& e) {
  if (!shapeOf(p.shape(), w.shape)) {
    e = {ErrorCode::kInvalidArgument,
         "wrench shape must be none, constant, sinusoid, square, steps or table"};
    return false;
  }
  if (w.shape == WrenchProfile::Shape::kSteps) {
    if (p.step_count() < 1 || p.step_count() > 1000 || !std::isfinite(p.step_duration_s()) ||
        p.step_duration_s() <= 0.0 || p.step_duration_s() > 3600.0) {
      e = {ErrorCode::kOutOfRange, "a steps wrench needs 1-1000 steps of (0, 3600] s"};
      return false;
    }
    w.steps = static_cast<int>(p.step_count());
    w.step_ns = std::llround(p.step_duration_s() * 1e9);
  }
  if (w.shape == WrenchProfile::Shape::kTable && !tableOf(p, w, e)) return false;
  if (!finiteWithin(p.point_in_link_m(), 3.0)) {
    e = {ErrorCode::kOutOfRange, "wrench point_in_link_m must be finite and within 3 m"};
    return false;
  }
  if (!finiteWithin(p.force_n(), 1000.0)) {
    e = {ErrorCode::kOutOfRange, "wrench force components must be finite and within +-1000 N"};
    return false;
  }
  const bool periodic =
      w.shape == WrenchProfile::Shape::kSinusoid || w.shape == WrenchProfile::Shape::kSquare;
  if (!std::isfinite(p.frequency_hz()) || p.frequency_hz() < 0.0 || p.frequency_hz() > 1000.0 ||
      (periodic && p.frequency_hz() == 0.0)) {
    e = {ErrorCode::kOutOfRange,
         "wrench frequency must be within (0, 1000] Hz for a periodic shape"};
    return false;
  }
  if (!std::isfinite(p.duration_s()) || p.duration_s() < 0.0 || p.duration_s() > 1e6) {
    e = {ErrorCode::kOutOfRange, "wrench duration must be finite and >= 0 s"};
    return false;
  }
  w.link =
      static_cast<int>(std::min<uint32_t>(p.link(), 1000)) - 1;  // no overflow; the core checks
  w.point_in_link = {p.point_in_link_m().x(), p.point_in_link_m().y(), p.point_in_link_m().z()};
  w.force_n = {p.force_n().x(), p.force_n().y(), p.force_n().z()};
  w.frequency_hz = p.frequency_hz();
  w.start_ns = p.start_time_ns();  // the loop moves a past start to now
  w.duration_ns = std::llround(p.duration_s() * 1e9);
  return true;
}

void fill(v1::GroundTruthSample& out, const TruthSample& t, int dof) {
  out.set_step(t.step);
  out.set_time_ns(t.time_ns);
  out.mutable_link_position_rad()->Reserve(dof);
  out.mutable_motor_position_rad()->Reserve(dof);
  for (int i = 0; i < dof; ++i) {
    out.add_link_position_rad(t.q[static_cast<size_t>(i)]);
    out.add_motor_position_rad(t.phi[static_cast<size_t>(i)]);
  }
  out.mutable_flange_position_m()->set_x(t.flange[0]);
  out.mutable_flange_position_m()->set_y(t.flange[1]);
  out.mutable_flange_position_m()->set_z(t.flange[2]);
}

}  // namespace

SessionChannel::SessionChannel(zmq::context_t& ctx, const std::string& endpoint,
                               const net::Security& security)
    : socket_(net::makeSocket(ctx, zmq::socket_type::router, net::sessionLimits(), security)),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (wake_fd_ < 0) throw std::runtime_error("session channel: eventfd failed");
  net::bindOrThrow(socket_, endpoint, "session", security);
}

SessionChannel::~SessionChannel() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  done_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  ::close(wake_fd_);
}

void SessionChannel::start() {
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
  job_.truth.clear();
  job_.wrench = WrenchProfile{};
  job_.body = {static_cast<const uint8_t*>(body.data()), body.size()};
  if (!job_.request.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    setError(job_.reply, ErrorCode::kMalformed, "session message is not a hil.v1.SessionRequest");
  } else {
    job_.reply.set_request_id(job_.request.request_id());
    if (job_.request.request_case() == v1::SessionRequest::REQUEST_NOT_SET) {
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    }
    if (job_.request.has_set_wrench()) {
      job_.wrench_ok =
          wrenchOf(job_.request.set_wrench().profile(), job_.wrench, job_.wrench_error);
    }
    if (!waitForLoop()) setError(job_.reply, ErrorCode::kInternal, "the daemon is stopping");
    finish();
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

// The ground-truth page in protobuf, from the plain copy the loop made.
void SessionChannel::finish() {
  if (job_.truth.empty() || !job_.reply.has_ground_truth()) return;
  auto* out = job_.reply.mutable_ground_truth();
  out->mutable_samples()->Reserve(static_cast<int>(job_.truth.size()));
  for (const TruthSample& t : job_.truth) fill(*out->add_samples(), t, job_.truth_joints);
}

bool SessionChannel::serveWaiting(SessionService& service) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !posted_ || done_) return false;
  uint64_t count = 0;
  (void)::read(wake_fd_, &count, sizeof count);
  lock.unlock();  // the session thread waits for done_: the job is ours until then
  service.execute(job_);
  lock.lock();
  done_ = true;
  lock.unlock();
  done_cv_.notify_one();
  return true;
}

}  // namespace hil::emu
