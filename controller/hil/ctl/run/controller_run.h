#pragma once
// hil-controller's run: load the config and the program, connect to the drive
// interface, clear latched faults when asked, wait until the law is ready, plan from
// where the arm is, run every cycle (the log streamed), write the summary. Any stop or
// exception after the connection disables the drives and ends the lease before it
// propagates (libfranka's ControlLoop).
#include <string>
#include <vector>

#include "hil/ctl/run/cycle_log.h"

namespace hil::ctl {

struct RunOptions {
  std::string drive_endpoint;
  std::string config_path;
  std::string program_path;
  std::string log_csv;       // per-cycle log, streamed (at most the last second unwritten)
  LogLimits log_limits;      // --max-size, --rotate: the log in parts
  std::string summary_json;  // windows of tagged segments, cycle counts
  std::string name;          // shown to the drive interface; empty: hil-controller@HOST:PID
  std::vector<std::string> config_settings;  // --set KEY=VALUE over the config's keys
  std::string curve_key;                     // CURVE: this controller's key pair and
  std::string server_key;                    // the drive interface's public key (off loopback)
  bool fault_reset = false;        // clear latched faults (after their cause) before starting
  bool realtime_priority = false;  // SCHED_FIFO and mlockall, as the daemons take them
};

//! The exit code of a run whose log or summary could not be written (a full disk, an I/O
//! error): it stopped there with the drives disabled, and stderr names the file and error.
inline constexpr int kExitOutputLost = 3;

// Returns the exit code (0 complete, 128 + signal after a stop signal, kExitOutputLost);
// prints the reason of a failure on stderr and throws it. Install the stop signals first
// (a hil_arm::StopSignals held by main).
int runController(const RunOptions& options);
//! Whether the program's first cycle has come (for the message of a stop that ends in an
//! exception: "before the program ran" only when it is true).
bool programStarted();
// "hil-controller@HOST:PID": unique among the controllers of a drive interface.
std::string defaultControllerName();

}  // namespace hil::ctl
