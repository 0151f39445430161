#pragma once
// The drive server on a ZeroMQ ROUTER endpoint, as hil-emulator and hil-bridge bind it:
// the transport (ZmqDriveTransport) and the server logic (DriveServer) over a back end.
#include <string>
#include <zmq.hpp>

#include "hil/drive/drive_server.h"
#include "hil/drive/drive_transport.h"
#include "hil/net/router_peer.h"
#include "hil/net/socket_factory.h"

namespace hil::drive {

class ZmqDriveTransport : public DriveTransport {
 public:
  //! Binds `endpoint` (throws std::runtime_error naming it when it cannot).
  ZmqDriveTransport(zmq::context_t& ctx, const std::string& endpoint,
                    const net::Security& security = {});
  //! For socket monitors and the blocking receive's timeout (ZMQ_RCVTIMEO).
  zmq::socket_t& socket() { return socket_; }
  const std::string& endpoint() const { return endpoint_; }

  bool receive(Incoming& message, bool block) override;
  SendStatus send(const Peer& to, std::span<const uint8_t> bytes) override;

 private:
  zmq::socket_t socket_;
  std::string endpoint_;
  net::PeerMessage incoming_;  // reused: the cycle does not allocate
};

//! A bound drive endpoint and the server behind it.
struct ZmqDriveChannel {
  ZmqDriveChannel(zmq::context_t& ctx, const std::string& endpoint, DriveBackend& backend,
                  const net::Security& security = {}, const std::string& server_name = "emulator")
      : transport(ctx, endpoint, security), server(transport, backend, server_name) {}
  ZmqDriveTransport transport;
  DriveServer server;
};

}  // namespace hil::drive
