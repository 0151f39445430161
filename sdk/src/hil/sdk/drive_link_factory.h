#pragma once
// The controller's drive link for an endpoint: shm://NAME the co-located fast path
// (ShmDriveLink), anything else ZeroMQ (ZmqDriveLink).
#include <memory>
#include <string>
#include <zmq.hpp>

#include "hil/net/socket_factory.h"
#include "hil/sdk/drive_link.h"

namespace hil::sdk {

//! Throws std::runtime_error naming the endpoint for CURVE on shm:// (local only: the
//! server admits by user id) and for an shm:// endpoint that does not parse.
std::unique_ptr<DriveLink> makeDriveLink(zmq::context_t& ctx, const std::string& endpoint,
                                         const net::Security& security = {});

}  // namespace hil::sdk
