#pragma once
// Every socket of the project is made here, so that each endpoint gets an explicit
// maximum message size, bounded high-water marks, LINGER 0 and heartbeats.
#include <cstdint>
#include <optional>
#include <string>
#include <zmq.hpp>

namespace hil::net {

struct SocketLimits {
  int64_t max_message_bytes = 1 << 20;
  int high_water_mark = 1000;
  int heartbeat_ivl_ms = 1000;
  int heartbeat_timeout_ms = 3000;
};

// Drive channel: small frames, a short queue (stale commands are worthless).
SocketLimits driveLimits();
// Session channel: ground-truth pages can be a few MB.
SocketLimits sessionLimits();
// Telemetry: batches of periods (50 by default); a bounded queue per observer, beyond which a slow
// observer loses batches (PUB never blocks the loop).
SocketLimits telemetryLimits();

// CURVE: encryption, and the server's ZAP handler authenticates each client key.
struct CurveServer {
  std::string secret_z85;
};
struct CurveClient {
  std::string server_public_z85;
  std::string public_z85;
  std::string secret_z85;
};
struct Security {
  std::optional<CurveServer> server;  // on bound sockets
  std::optional<CurveClient> client;  // on connecting sockets
};
inline constexpr const char* kZapDomain = "hil";

zmq::socket_t makeSocket(zmq::context_t& ctx, zmq::socket_type type, const SocketLimits& limits,
                         const Security& security = {});

// A throwing bind with a message naming the endpoint.
void bindOrThrow(zmq::socket_t& socket, const std::string& endpoint, const char* what);

// Path of an ipc:// endpoint, or empty.
std::string ipcPath(const std::string& endpoint);

}  // namespace hil::net
