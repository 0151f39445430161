#include "hil/net/server_access.h"

#include <cstdio>
#include <stdexcept>

#include "hil/net/curve_keys.h"
#include "hil/net/endpoint_address.h"

namespace hil::net {

void checkServerAccess(const ServerAccessOptions& opt, const std::vector<std::string>& endpoints) {
  if (!opt.curve_key_path.empty() && opt.allow_path.empty()) {
    throw std::runtime_error("--curve-key needs --allow (the clients' public keys)");
  }
  if (opt.curve_key_path.empty() && !opt.allow_path.empty()) {
    throw std::runtime_error("--allow needs --curve-key (the server's own key pair)");
  }
  for (const std::string& e : endpoints) {
    if (e.empty()) continue;
    if (const std::string problem = endpointFormProblem(e, "", true); !problem.empty())
      throw std::runtime_error(problem);
  }
  if (!opt.curve_key_path.empty()) return;
  for (const std::string& e : endpoints) {
    if (e.empty()) continue;
    const EndpointReach reach = classifyEndpoint(e);
    if (!reach.on_loopback) {
      throw std::runtime_error("endpoint " + e + " would listen on " + reach.why +
                               ", which is not on loopback: strangers could reach the drives. "
                               "Give --curve-key and --allow (hilctl keygen makes the keys)");
    }
  }
}

ServerAccess makeServerAccess(zmq::context_t& ctx, const ServerAccessOptions& opt,
                              std::atomic<uint64_t>& refused, const std::string& program) {
  ServerAccess access;
  if (opt.curve_key_path.empty()) return access;
  const CurveKeyPair keys = loadCurveKeyFile(opt.curve_key_path);
  access.zap =
      std::make_unique<ZapHandler>(ctx, loadCurveAllowList(opt.allow_path), refused, program);
  access.security.server = CurveServer{keys.secret_z85};
  std::fprintf(stderr, "%s: CURVE on every endpoint, server key %s\n", program.c_str(),
               keys.public_z85.c_str());
  return access;
}

}  // namespace hil::net
