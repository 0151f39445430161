#include "hil/net/zap_handler.h"

#include <zmq.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "hil/net/socket_factory.h"

namespace hil::net {

ZapHandler::ZapHandler(zmq::context_t& ctx, const std::vector<std::string>& allowed_z85,
                       std::atomic<uint64_t>& refused, std::string program)
    : ctx_(ctx),
      program_(std::move(program)),
      socket_(ctx, zmq::socket_type::rep),
      allowed_(allowed_z85.begin(), allowed_z85.end()),
      refused_(refused) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::rcvtimeo, 100);
  socket_.bind("inproc://zeromq.zap.01");
  thread_ = std::thread([this] { serve(); });
}

ZapHandler::~ZapHandler() {
  stop_ = true;
  thread_.join();
}

void ZapHandler::watch(zmq::socket_t& socket, const std::string& name) {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  const std::string address = "inproc://hil-zap-monitor-" + std::to_string(next_monitor_++);
  if (zmq_socket_monitor(
          socket.handle(), address.c_str(),
          ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) != 0) {
    throw std::runtime_error("cannot monitor the " + name + " endpoint");
  }
  pending_.emplace_back(address, name);
}

void ZapHandler::takeNewMonitors() {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  for (const auto& [address, name] : pending_) {
    auto m = std::make_unique<Monitor>(Monitor{zmq::socket_t(ctx_, zmq::socket_type::pair), name});
    m->pair.set(zmq::sockopt::linger, 0);
    m->pair.connect(address);
    monitors_.push_back(std::move(m));
  }
  pending_.clear();
}

// A monitor event: [uint16 event, uint32 value][endpoint]. A socket that closes (a new
// scenario) sends MONITOR_STOPPED; its monitor goes with it.
void ZapHandler::readMonitor(Monitor& m) {
  zmq::message_t event, endpoint;
  if (!m.pair.recv(event, zmq::recv_flags::dontwait)) return;
  if (event.more()) (void)m.pair.recv(endpoint);
  if (event.size() < 6) return;
  uint16_t id = 0;
  uint32_t value = 0;
  std::memcpy(&id, event.data(), 2);
  std::memcpy(&value, static_cast<const uint8_t*>(event.data()) + 2, 4);
  if (id == ZMQ_EVENT_MONITOR_STOPPED) {
    m.name.clear();
    return;
  }
  refused_.fetch_add(1);
  // A refused client retries every 100 ms: one line a second is enough.
  const auto now = std::chrono::steady_clock::now();
  if (now - m.logged < std::chrono::seconds(1)) return;
  m.logged = now;
  std::fprintf(stderr,
               "%s: refused a client without CURVE (or with a broken handshake) on the "
               "%s endpoint %s (protocol error 0x%x)\n",
               program_.c_str(), m.name.c_str(), endpoint.to_string().c_str(), value);
}

void ZapHandler::serve() {
  while (!stop_.load()) {
    takeNewMonitors();
    std::erase_if(monitors_, [](const auto& m) { return m->name.empty(); });
    std::vector<zmq::pollitem_t> items{{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    for (const auto& m : monitors_) items.push_back({m->pair.handle(), 0, ZMQ_POLLIN, 0});
    try {
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(100));
    } catch (const zmq::error_t&) {
      continue;
    }
    for (size_t i = 1; i < items.size(); ++i) {
      if (items[i].revents & ZMQ_POLLIN) readMonitor(*monitors_[i - 1]);
    }
    if (items[0].revents & ZMQ_POLLIN) answerRequest();
  }
}

// One ZAP request (RFC 27): version, request id, domain, address, identity, mechanism,
// credentials; answered 200 for an allowed CURVE key, 400 otherwise.
void ZapHandler::answerRequest() {
  std::array<zmq::message_t, 8> f;
  size_t n = 0;
  try {
    if (!socket_.recv(f[0], zmq::recv_flags::dontwait)) return;
    n = 1;
    while (f[n - 1].more() && n < f.size()) {
      (void)socket_.recv(f[n]);
      ++n;
    }
    while (f[n - 1].more()) {  // more frames than RFC 27 has: drain them
      zmq::message_t extra;
      (void)socket_.recv(extra);
      if (!extra.more()) break;
    }
  } catch (const zmq::error_t&) {
    return;
  }
  const std::string version = n > 0 ? f[0].to_string() : "";
  const std::string request_id = n > 1 ? f[1].to_string() : "";
  const std::string domain = n > 2 ? f[2].to_string() : "";
  const std::string address = n > 3 ? f[3].to_string() : "";
  const std::string mechanism = n > 5 ? f[5].to_string() : "";
  std::string key;
  if (mechanism == "CURVE" && n > 6 && f[6].size() == 32) {
    char z85[41];
    zmq_z85_encode(z85, static_cast<const uint8_t*>(f[6].data()), 32);
    key = z85;
  }
  const bool ok =
      version == "1.0" && domain == net::kZapDomain && !key.empty() && allowed_.count(key) > 0;
  if (!ok) countRefusal(mechanism, address, key);
  const char* status = ok ? "200" : "400";
  const char* text = ok ? "OK" : "key not allowed";
  socket_.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
  socket_.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
  socket_.send(zmq::buffer(status, 3), zmq::send_flags::sndmore);
  socket_.send(zmq::buffer(std::string(text)), zmq::send_flags::sndmore);
  socket_.send(zmq::buffer(ok ? key : std::string()), zmq::send_flags::sndmore);
  socket_.send(zmq::message_t(), zmq::send_flags::none);
}

// Each retry of a refused client is counted; its line is written once a second.
void ZapHandler::countRefusal(const std::string& mechanism, const std::string& address,
                              const std::string& key) {
  refused_.fetch_add(1);
  const auto now = std::chrono::steady_clock::now();
  auto& last = last_logged_[key + "@" + address];
  if (now - last < std::chrono::seconds(1)) return;
  last = now;
  std::fprintf(stderr, "%s: refused a %s client from %s: %s\n", program_.c_str(),
               mechanism.empty() ? "?" : mechanism.c_str(), address.c_str(),
               key.empty() ? "no CURVE key" : ("key " + key + " is not allowed").c_str());
}

}  // namespace hil::net
