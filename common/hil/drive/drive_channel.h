#pragma once
// A bound drive endpoint and the server behind it, the transport chosen by the endpoint's
// scheme: shm://NAME the co-located fast path (ShmDriveTransport), anything else ZeroMQ
// (ipc://, tcp://; ZmqDriveTransport). hil-emulator and hil-bridge serve through this.
#include <chrono>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "hil/drive/drive_server.h"
#include "hil/drive/shm_drive_transport.h"
#include "hil/drive/zmq_drive_channel.h"

namespace hil::drive {

class DriveChannel {
  // Declared before the server, which is built on it.
  std::unique_ptr<ZmqDriveTransport> zmq_;
  std::unique_ptr<ShmDriveTransport> shm_;
  DriveTransport& bind(zmq::context_t& ctx, const std::string& endpoint,
                       const net::Security& security);

 public:
  //! Binds `endpoint`; throws std::runtime_error naming it when it cannot, or when CURVE
  //! is asked of an shm:// endpoint (local only: its peers are admitted by user id).
  DriveChannel(zmq::context_t& ctx, const std::string& endpoint, DriveBackend& backend,
               const net::Security& security = {}, const std::string& server_name = "emulator");
  DriveServer server;

  const std::string& endpoint() const { return zmq_ ? zmq_->endpoint() : shm_->endpoint(); }
  //! How long server.drain(true) waits for a first message.
  void setReceiveTimeout(std::chrono::milliseconds timeout);
  //! What to poll while no controller runs: readable when a message (ZeroMQ) or a
  //! connection or disconnection (shm: its Hello then waits at most the next drain) came.
  zmq::pollitem_t pollItem();
  //! The ZeroMQ socket, for ZAP monitors; null on shm://.
  zmq::socket_t* zmqSocket() { return zmq_ ? &zmq_->socket() : nullptr; }
};

}  // namespace hil::drive
