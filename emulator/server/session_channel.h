#pragma once
// The session channel's server end (ZeroMQ ROUTER): typed requests, exactly one typed
// reply each (an Error reply when the request cannot be carried out).
#include <string>
#include <zmq.hpp>

#include "server/daemon_stats.h"
#include "server/drive_channel.h"
#include "server/emulator_core.h"

namespace hil::emu {

class SessionChannel {
 public:
  SessionChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
                 const DriveChannel& drive, const DaemonStats& stats);
  zmq::socket_t& socket() { return socket_; }
  void drain();
  uint64_t malformed() const { return malformed_; }

 private:
  std::string handle(const zmq::message_t& body);

  EmulatorCore& core_;
  const DriveChannel& drive_;
  const DaemonStats& stats_;
  zmq::socket_t socket_;
  uint64_t malformed_ = 0;
};

}  // namespace hil::emu
