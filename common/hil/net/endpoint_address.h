#pragma once
// Where a ZeroMQ endpoint string really listens, classified the way libzmq reads it, so
// that "any endpoint off loopback needs CURVE" holds for every form libzmq accepts:
//   tcp://[SOURCE;]ADDRESS:PORT  ADDRESS = *, an IPv4 form (127.1, 0x7f000001, 0), [IPv6],
//                                an interface name (lo, eth0) or a host name;
//   ws://ADDRESS:PORT/PATH       the same ADDRESS forms;
//   ipc://PATH, ipc://@ABSTRACT, inproc://NAME  never leave the machine.
// For a bind, libzmq ignores the SOURCE part and binds ADDRESS. A name is resolved (an
// interface to its addresses, a host to all of its addresses): the endpoint is on
// loopback only if every address is. Anything not understood is off loopback.
#include <functional>
#include <string>
#include <vector>

namespace hil::net {

// Numeric addresses ("127.0.0.1", "::1") a name stands for; empty if it names nothing.
using AddressResolver = std::function<std::vector<std::string>(const std::string& name)>;

// Interface addresses first (getifaddrs), then the host's addresses (getaddrinfo).
std::vector<std::string> resolveOnThisMachine(const std::string& name);

struct EndpointReach {
  bool on_loopback = false;
  std::string why;  // what it listens on, for a message: "0.0.0.0 (every interface)"
};

// What is wrong with the form of `endpoint` as an address to bind or connect, or empty:
// a transport this project speaks (tcp, ipc, inproc; shm where `shm_allowed`) and, for
// tcp, HOST:PORT. `what` names the endpoint in the text ("drive", "session"), may be "".
// libzmq itself says only "Invalid argument" or "Protocol not supported".
std::string endpointFormProblem(const std::string& endpoint, const std::string& what,
                                bool shm_allowed);

EndpointReach classifyEndpoint(const std::string& endpoint,
                               const AddressResolver& resolve = resolveOnThisMachine);
inline bool isLoopback(const std::string& endpoint) {
  return classifyEndpoint(endpoint).on_loopback;
}

}  // namespace hil::net
