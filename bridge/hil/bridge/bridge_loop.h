#pragma once
// hil-bridge's loop: the shared drive server (hil/drive) on its drive endpoint over a
// HardwareDrive on an IoBackend, and the shared session channel (hil/session) on its
// session endpoint for status and the event log (BridgeSession), served between periods. Realtime:
// one period every control period on the monotonic clock (SCHED_FIFO and mlockall when permitted):
// messages in, one period of the drives, feedback out. Lockstep (the fake back end only): a valid
// command runs a period. When `stop` is set (SIGTERM, SIGINT) the outputs go to the safe state
// before anything else, within the period the loop is in.
#include <atomic>
#include <string>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/io_backend.h"
#include "hil/net/server_access.h"

namespace hil::bridge {

struct BridgeOptions {
  std::string drive_endpoint = "ipc:///tmp/hil-bridge-drive";
  std::string session_endpoint;     //!< empty: the config's session_endpoint
  net::ServerAccessOptions access;  //!< CURVE: required when the endpoint is off loopback
  bool realtime_priority = true;    //!< ask for SCHED_FIFO and mlockall (warns when refused)
};

// Serves until `stop`; returns the exit code (0). Throws std::runtime_error before
// serving when the endpoint cannot be bound or the access options are refused.
int runBridge(const BridgeConfig& config, IoBackend& io, const BridgeOptions& options,
              std::atomic<bool>& stop);

}  // namespace hil::bridge
