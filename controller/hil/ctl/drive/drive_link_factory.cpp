#include "hil/ctl/drive/drive_link_factory.h"

#include <stdexcept>

#include "hil/ctl/drive/drive_client.h"
#include "hil/ctl/drive/shm_drive_link.h"
#include "hil/drive/shm_endpoint.h"

namespace hil::ctl {

std::unique_ptr<DriveLink> makeDriveLink(zmq::context_t& ctx, const std::string& endpoint,
                                         const net::Security& security) {
  if (!drive::isShmEndpoint(endpoint))
    return std::make_unique<DriveClient>(ctx, endpoint, security);
  if (security.client) {
    throw std::runtime_error("drive endpoint " + endpoint +
                             ": CURVE does not apply to shm:// (local only; the server admits "
                             "its peers by user id). Drop --curve-key, or use ipc:// or tcp://");
  }
  return std::make_unique<ShmDriveLink>(endpoint);
}

}  // namespace hil::ctl
