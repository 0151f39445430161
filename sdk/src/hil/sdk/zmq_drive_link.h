#pragma once
// The controller's end of the drive channel (ZeroMQ DEALER). Every wait has a timeout:
// a silent emulator or hardware bridge is reported, never waited for forever.
#include <chrono>
#include <string>
#include <zmq.hpp>

#include "hil/net/handshake_watch.h"
#include "hil/net/socket_factory.h"
#include "hil/sdk/drive_link.h"
#include "hil/wire/drive_codec.h"

namespace hil::sdk {

class ZmqDriveLink : public DriveLink {
 public:
  ZmqDriveLink(zmq::context_t& ctx, const std::string& endpoint,
               const net::Security& security = {});
  HandshakeInfo connect(const std::string& client_name, std::chrono::milliseconds timeout) override;
  // Waits for feedback; in realtime, then takes any newer frames already queued, so that
  // a controller that fell behind works on the newest state, not on a backlog.
  ReceiveStatus receive(DriveFeedbackFrame& feedback, WireError& error,
                        std::chrono::milliseconds timeout) override;
  uint64_t skippedFeedback() const { return skipped_; }
  bool send(const DriveCommandFrame& command) override;
  void goodbye() override;

 private:
  ReceiveStatus decode(DriveFeedbackFrame& feedback, WireError& error);
  // One Hello and its answer within `left` of the connect's `timeout` (which the message
  // names).
  HandshakeInfo hello(const std::string& name, std::chrono::milliseconds left,
                      std::chrono::milliseconds timeout);
  HandshakeInfo awaitHandshake(std::chrono::milliseconds left, std::chrono::milliseconds timeout);
  [[noreturn]] void throwNoHandshake(std::chrono::milliseconds timeout);

  std::string endpoint_;
  DriveCodec codec_;
  zmq::socket_t socket_;
  net::HandshakeWatch handshake_watch_;  // why a handshake never came (CURVE)
  zmq::message_t header_, msg_;
  std::chrono::milliseconds receive_timeout_{-1};
  uint64_t skipped_ = 0;
  bool drain_backlog_ = false;
  HandshakeInfo scratch_handshake_;
  DriveFeedbackFrame scratch_feedback_;
};

}  // namespace hil::sdk
