#pragma once
// The session channel's server end (ZeroMQ ROUTER): typed requests, exactly one typed
// reply each (an Error reply when the request cannot be carried out).
#include <string>
#include <zmq.hpp>

#include "server/daemon_stats.h"
#include "server/drive_channel.h"
#include "server/emulator_core.h"
#include "server/telemetry.h"

namespace hil::v1 {
class SessionRequest;
class SessionReply;
class RecordingReply;
}  // namespace hil::v1

namespace hil::emu {

class SessionChannel {
 public:
  SessionChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
                 const DriveChannel& drive, const DaemonStats& stats, Telemetry& telemetry);
  zmq::socket_t& socket() { return socket_; }
  void drain();
  uint64_t malformed() const { return malformed_; }

 private:
  std::string handle(const zmq::message_t& body);
  void serve(const v1::SessionRequest& req, v1::SessionReply& rep);
  void fillRecording(v1::RecordingReply& r) const;

  EmulatorCore& core_;
  const DriveChannel& drive_;
  const DaemonStats& stats_;
  Telemetry& telemetry_;
  zmq::socket_t socket_;
  uint64_t malformed_ = 0;
};

}  // namespace hil::emu
