#include "hil/net/socket_factory.h"

#include <stdexcept>

#include "hil/net/endpoint_address.h"

namespace hil::net {

SocketLimits driveLimits() {
  SocketLimits l;
  l.max_message_bytes = 64 * 1024;
  l.high_water_mark = 100;
  return l;
}

// The largest legitimate session message is a set_wrench with a 100000-sample table
// (4.0 MB); a ground-truth page is at most 2000 samples (~0.35 MB with 8 joints). The
// channel carries out requests of at most 5 MB (session_channel.h) and refuses bigger
// ones in words up to this hard limit, beyond which ZeroMQ ends the connection. A queue
// of 4 messages per peer and direction bounds what a client that does not read can make
// the daemon hold: 4 replies (~1.4 MB) out, 4 requests (~32 MB) in.
SocketLimits sessionLimits() {
  SocketLimits l;
  l.max_message_bytes = 8 << 20;
  l.high_water_mark = 4;
  return l;
}

SocketLimits telemetryLimits() {
  SocketLimits l;
  l.max_message_bytes = 1 << 20;
  l.high_water_mark = 200;  // batches of 50 periods: 10 s of them at 1 kHz
  return l;
}

zmq::socket_t makeSocket(zmq::context_t& ctx, zmq::socket_type type, const SocketLimits& limits,
                         const Security& security) {
  zmq::socket_t s(ctx, type);
  if (security.server) {
    s.set(zmq::sockopt::curve_server, 1);
    s.set(zmq::sockopt::curve_secretkey, security.server->secret_z85);
    s.set(zmq::sockopt::zap_domain, kZapDomain);
  } else if (security.client) {
    s.set(zmq::sockopt::curve_serverkey, security.client->server_public_z85);
    s.set(zmq::sockopt::curve_publickey, security.client->public_z85);
    s.set(zmq::sockopt::curve_secretkey, security.client->secret_z85);
  }
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::maxmsgsize, limits.max_message_bytes);
  s.set(zmq::sockopt::sndhwm, limits.high_water_mark);
  s.set(zmq::sockopt::rcvhwm, limits.high_water_mark);
  s.set(zmq::sockopt::tcp_keepalive, 1);
  s.set(zmq::sockopt::tcp_keepalive_idle, limits.keepalive_idle_s);
  s.set(zmq::sockopt::tcp_keepalive_intvl, 1);
  s.set(zmq::sockopt::tcp_keepalive_cnt, limits.keepalive_count);
  if (type == zmq::socket_type::router) {
    // A reply to a peer that has gone is an error we see, not a silent drop.
    s.set(zmq::sockopt::router_mandatory, 1);
  }
  return s;
}

void bindOrThrow(zmq::socket_t& socket, const std::string& endpoint, const char* what,
                 const Security& security) {
  if (const std::string problem = endpointFormProblem(endpoint, what, false); !problem.empty())
    throw std::invalid_argument(problem);
  try {
    socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error(std::string("cannot bind the ") + what + " endpoint '" + endpoint +
                             "': " + e.what());
  }
  if (security.server) return;
  const std::string bound = socket.get(zmq::sockopt::last_endpoint);
  const EndpointReach reach = classifyEndpoint(bound);
  if (!reach.on_loopback) {
    socket.close();
    throw std::runtime_error(std::string("the ") + what + " endpoint '" + endpoint + "' bound " +
                             bound + ", " + reach.why +
                             ", not on loopback: refused without CURVE (give --curve-key and "
                             "--allow; hilctl keygen makes the keys)");
  }
}

void connectOrThrow(zmq::socket_t& socket, const std::string& endpoint, const char* what) {
  if (const std::string problem = endpointFormProblem(endpoint, what, false); !problem.empty())
    throw std::invalid_argument(problem);
  try {
    socket.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw std::invalid_argument(std::string("cannot connect to the ") + what + " endpoint '" +
                                endpoint + "': " + e.what());
  }
}

std::string ipcPath(const std::string& endpoint) {
  const std::string prefix = "ipc://";
  if (endpoint.rfind(prefix, 0) != 0) return {};
  return endpoint.substr(prefix.size());
}

}  // namespace hil::net
