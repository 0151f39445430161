#pragma once
// Who may reach a server's endpoints (hil-emulator, hil-bridge): CURVE on every endpoint
// with an allow-list of client keys checked by a ZAP handler, or no encryption and then
// loopback endpoints only.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "hil/net/socket_factory.h"
#include "hil/net/zap_handler.h"

namespace hil::net {

struct ServerAccessOptions {
  std::string curve_key_path;  //!< the server's key pair (hilctl keygen); empty: no CURVE
  std::string allow_path;      //!< the clients' public keys
};

// Refuses an endpoint off loopback without CURVE keys, and half a key configuration
// (std::runtime_error naming the endpoint or the missing option).
void checkServerAccess(const ServerAccessOptions& options,
                       const std::vector<std::string>& endpoints);

struct ServerAccess {
  Security security;                //!< for every socket the server binds
  std::unique_ptr<ZapHandler> zap;  //!< null without CURVE
};

// CURVE with an allow-list (the ZAP handler bound on `ctx` before any socket), or open.
// `program` starts the log lines; `refused` counts the clients turned away.
ServerAccess makeServerAccess(zmq::context_t& ctx, const ServerAccessOptions& options,
                              std::atomic<uint64_t>& refused, const std::string& program);

}  // namespace hil::net
