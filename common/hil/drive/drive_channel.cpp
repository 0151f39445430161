#include "hil/drive/drive_channel.h"

#include <stdexcept>

namespace hil::drive {

DriveTransport& DriveChannel::bind(zmq::context_t& ctx, const std::string& endpoint,
                                   const net::Security& security) {
  if (!isShmEndpoint(endpoint)) {
    zmq_ = std::make_unique<ZmqDriveTransport>(ctx, endpoint, security);
    return *zmq_;
  }
  if (security.server) {
    throw std::runtime_error("drive endpoint " + endpoint +
                             ": CURVE does not apply to shm:// (local only; its peers are "
                             "admitted by user id, SO_PEERCRED). Drop --curve-key, or use an "
                             "ipc:// or tcp:// drive endpoint");
  }
  shm_ = std::make_unique<ShmDriveTransport>(endpoint);
  return *shm_;
}

DriveChannel::DriveChannel(zmq::context_t& ctx, const std::string& endpoint, DriveBackend& backend,
                           const net::Security& security, const std::string& server_name)
    : server(bind(ctx, endpoint, security), backend, server_name) {}

void DriveChannel::setReceiveTimeout(std::chrono::milliseconds timeout) {
  if (zmq_) {
    zmq_->socket().set(zmq::sockopt::rcvtimeo, static_cast<int>(timeout.count()));
  } else {
    shm_->setReceiveTimeout(timeout);
  }
}

zmq::pollitem_t DriveChannel::pollItem() {
  if (zmq_) return {zmq_->socket().handle(), 0, ZMQ_POLLIN, 0};
  return {nullptr, shm_->pollFd(), ZMQ_POLLIN, 0};
}

}  // namespace hil::drive
