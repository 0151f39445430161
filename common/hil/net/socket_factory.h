#pragma once
// Every socket of the project is made here, so that each endpoint gets an explicit
// maximum message size, bounded high-water marks, LINGER 0 and TCP keepalive.
//
// No ZMTP heartbeats: in libzmq 4.3.4 (Debian 12) a peer that disconnects while the
// pipe it fills is full leaves its engine in an I/O-error state, and the next heartbeat
// timer asserts (!_io_error, stream_engine_base.cpp:331) and aborts the process: any
// client could bring the daemon down by flooding a socket and closing it (libzmq issue
// #4364, fixed upstream in d1d7f765, after 4.3.4). A dead ipc or tcp peer is seen at
// once when its process ends (the kernel closes the connection); a vanished host on tcp
// by keepalive probes; a silent controller by the lease timeout and the watchdog.
#include <cstdint>
#include <optional>
#include <string>
#include <zmq.hpp>

namespace hil::net {

struct SocketLimits {
  int64_t max_message_bytes = 1 << 20;
  int high_water_mark = 1000;
  int keepalive_idle_s = 5;  // tcp: probes after 5 s of silence, one a second,
  int keepalive_count = 3;   // the connection dropped after 3 unanswered (8 s)
};

// Drive channel: small frames, a short queue (stale commands are worthless).
SocketLimits driveLimits();
// Session channel: the largest request (a 100000-sample wrench table) is 4 MB.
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

// A throwing bind with a message naming the endpoint. Without a CURVE server key the
// address libzmq really bound (ZMQ_LAST_ENDPOINT) must be on loopback: otherwise the
// socket is closed again and the bind refused, whatever the endpoint string looked like.
void bindOrThrow(zmq::socket_t& socket, const std::string& endpoint, const char* what,
                 const Security& security);

// A throwing connect with a message naming the endpoint and what is wrong with its form
// (endpointFormProblem): std::invalid_argument. libzmq connects lazily: a well-formed
// endpoint nobody serves is not an error here.
void connectOrThrow(zmq::socket_t& socket, const std::string& endpoint, const char* what);

// Path of an ipc:// endpoint, or empty.
std::string ipcPath(const std::string& endpoint);

}  // namespace hil::net
