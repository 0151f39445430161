#include "server/zap_handler.h"

#include <zmq.h>

#include <array>
#include <cstdio>

#include "hil/net/socket_factory.h"

namespace hil::emu {

ZapHandler::ZapHandler(zmq::context_t& ctx, const std::vector<std::string>& allowed_z85,
                       std::atomic<uint64_t>& refused)
    : socket_(ctx, zmq::socket_type::rep),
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

void ZapHandler::serve() {
  while (!stop_.load()) {
    // version, request id, domain, address, identity, mechanism, credentials...
    std::array<zmq::message_t, 8> f;
    size_t n = 0;
    try {
      if (!socket_.recv(f[0])) continue;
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
      if (stop_.load()) return;
      continue;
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
    if (!ok) {
      refused_.fetch_add(1);
      std::fprintf(stderr, "hil-emulator: refused a %s client from %s: %s\n",
                   mechanism.empty() ? "?" : mechanism.c_str(), address.c_str(),
                   key.empty() ? "no CURVE key" : ("key " + key + " is not allowed").c_str());
    }
    const char* status = ok ? "200" : "400";
    const char* text = ok ? "OK" : "key not allowed";
    socket_.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(status, 3), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(std::string(text)), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(ok ? key : std::string()), zmq::send_flags::sndmore);
    socket_.send(zmq::message_t(), zmq::send_flags::none);
  }
}

}  // namespace hil::emu
