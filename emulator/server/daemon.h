#pragma once
// The daemon's clock loop: binds the drive and session endpoints and serves until
// `stop` is set. Lockstep: a period passes when a valid command arrives. Realtime:
// a period passes every control period on the emulator's own clock, with the command
// latched last; periods that start after the next deadline are counted as late.
#include <atomic>
#include <string>

#include "config/emulator_config.h"

namespace hil::emu {

struct DaemonOptions {
  std::string drive_endpoint = "ipc:///tmp/hil-drive";
  std::string session_endpoint = "ipc:///tmp/hil-session";
  bool realtime_priority = false;  // SCHED_FIFO + mlockall when allowed
};

// Returns the process exit code.
int runDaemon(const EmulatorConfig& config, const DaemonOptions& options, std::atomic<bool>& stop);

}  // namespace hil::emu
