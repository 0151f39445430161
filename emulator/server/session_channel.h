#pragma once
// The session channel's server end (ZeroMQ ROUTER): typed requests, exactly one typed
// reply each (an Error reply when the request cannot be carried out).
#include <functional>
#include <stdexcept>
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

// A scenario the daemon would not load, with the reason (a config error names the file
// and the key).
class ScenarioRefused : public std::runtime_error {
 public:
  ScenarioRefused(ErrorCode code, const std::string& what)
      : std::runtime_error(what), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

class SessionChannel {
 public:
  SessionChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
                 const DriveChannel& drive, const DaemonStats& stats, Telemetry& telemetry,
                 const net::Security& security = {});
  zmq::socket_t& socket() { return socket_; }
  // Loads the scenario at a path or throws ScenarioRefused; the daemon provides it.
  void setScenarioLoader(std::function<void(const std::string&)> loader) {
    loader_ = std::move(loader);
  }
  // After a scenario load: the new core and channels.
  void rebind(EmulatorCore& core, const DriveChannel& drive, Telemetry& telemetry) {
    core_ = &core, drive_ = &drive, telemetry_ = &telemetry;
  }
  void drain();
  uint64_t malformed() const { return malformed_; }

 private:
  std::string handle(const zmq::message_t& body);
  void serve(const v1::SessionRequest& req, v1::SessionReply& rep);
  void fillRecording(v1::RecordingReply& r) const;

  EmulatorCore* core_;
  const DriveChannel* drive_;
  const DaemonStats& stats_;
  Telemetry* telemetry_;
  std::function<void(const std::string&)> loader_;
  zmq::socket_t socket_;
  uint64_t malformed_ = 0;
  std::array<uint64_t, kErrorCodeCount> errors_{};
};

}  // namespace hil::emu
