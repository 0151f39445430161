#include "hil/sdk/drive_link_factory.h"

#include "hil_arm/errors.h"

#include "hil/drive/shm_endpoint.h"
#include "hil/net/endpoint_address.h"
#include "hil/sdk/shm_drive_link.h"
#include "hil/sdk/zmq_drive_link.h"

namespace hil::sdk {

std::unique_ptr<DriveLink> makeDriveLink(zmq::context_t& ctx, const std::string& endpoint,
                                         const net::Security& security) {
  if (const std::string problem = net::endpointFormProblem(endpoint, "drive", true);
      !problem.empty())
    throw hil_arm::NetworkException(problem);
  if (!drive::isShmEndpoint(endpoint))
    return std::make_unique<ZmqDriveLink>(ctx, endpoint, security);
  if (security.client) {
    throw hil_arm::NetworkException(
        "drive endpoint " + endpoint +
        ": CURVE does not apply to shm:// (local only; the server admits "
        "its peers by user id). Drop --curve-key, or use ipc:// or tcp://");
  }
  return std::make_unique<ShmDriveLink>(endpoint);
}

}  // namespace hil::sdk
