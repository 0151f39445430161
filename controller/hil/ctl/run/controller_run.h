#pragma once
// hil-controller's run: load the config and the program, connect to the drive
// interface, clear latched faults when asked, wait until the law is ready, plan from
// where the arm is, run every cycle, write the log and the summary. Any stop or
// exception after the connection disables the drives and ends the lease before it
// propagates (libfranka's ControlLoop).
#include <string>

namespace hil::ctl {

struct RunOptions {
  std::string drive_endpoint;
  std::string config_path;
  std::string program_path;
  std::string log_csv;       // per-cycle log, written at the end (also after a stop)
  std::string summary_json;  // windows of tagged segments, cycle counts
  std::string name = "hil-controller";
  double dpf_tau_s = 0.0;           // > 0: overrides the law's DPF time constant (tau sweeps)
  std::string tracker_calibration;  // non-empty: overrides the config's tracker: calibration
  std::string curve_key;            // CURVE: this controller's key pair and
  std::string server_key;           // the drive interface's public key (off loopback)
  bool fault_reset = false;         // clear latched faults (after their cause) before starting
};

// Returns the exit code; prints the reason of a failure on stderr.
int runController(const RunOptions& options);

}  // namespace hil::ctl
