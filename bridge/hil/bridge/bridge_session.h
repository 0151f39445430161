#pragma once
// hil-bridge's handler of the shared session channel (hil/session): status (server kind,
// lease, periods, fault word, watchdog, loop statistics) and the event log, which is all
// `hilctl status` and `hilctl watch` ask. What only an emulator can do (reset, payload,
// ground truth, wrench, probe, recording, scenario, fault injection, telemetry) is
// refused with ERROR_CODE_UNIMPLEMENTED "... is not served by a bridge"; the bridge goes
// on serving. Runs on the loop thread, between periods, like the emulator's.
#include <atomic>
#include <cstdint>
#include <string>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_server.h"
#include "hil/drive/event_log.h"
#include "hil/session/session_channel.h"

namespace hil::bridge {

//! What the loop counts and where it serves, for status.
struct BridgeLoopStats {
  std::string drive_endpoint;
  uint64_t late_periods = 0;  //!< realtime: periods that started after the next deadline
  std::atomic<uint64_t> auth_refused{0};
};

class BridgeSession : public session::SessionHandler {
 public:
  BridgeSession(const BridgeConfig& config, const HardwareDrive& drive,
                const drive::DriveServer& server, const drive::EventLog& events,
                const BridgeLoopStats& stats, const session::SessionCounters& counters)
      : config_(config),
        drive_(drive),
        server_(server),
        events_(events),
        stats_(stats),
        counters_(counters) {}
  void execute(session::SessionExchange& x) override;

 private:
  DaemonStatus status() const;

  const BridgeConfig& config_;
  const HardwareDrive& drive_;
  const drive::DriveServer& server_;
  const drive::EventLog& events_;
  const BridgeLoopStats& stats_;
  const session::SessionCounters& counters_;
};

}  // namespace hil::bridge
