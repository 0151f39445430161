#pragma once
// The daemon's clock loop: binds the drive, session and telemetry endpoints, serves until
// `stop` is set. Lockstep: a period passes when a valid command arrives. Realtime:
// a period passes every control period on the emulator's own clock, with the command
// latched last; periods that start after the next deadline are counted as late.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/recorder.h"

namespace hil::emu {

struct DaemonOptions {
  std::string drive_endpoint = "ipc:///tmp/hil-drive";
  std::string session_endpoint = "ipc:///tmp/hil-session";
  std::string telemetry_endpoint = "ipc:///tmp/hil-telemetry";  // empty: no stream
  int telemetry_batch = 50;       // periods per telemetry message: 50 ms at 1 kHz
  std::string config_path;        // for recordings' headers
  std::string record_path;        // non-empty: record from the start
  RecordingLimits record_limits;  // its size limit and rotation
  // Tests only: the recording's writes fail with ENOSPC after this many bytes (0: never),
  // as on a full disk (HIL_TEST_RECORDING_FAIL_AFTER_BYTES in hil-emulator's environment).
  uint64_t record_fail_after_bytes = 0;
  bool realtime_priority = false;  // SCHED_FIFO + mlockall when allowed
  // Command-line overrides, applied to every scenario the daemon loads.
  std::optional<TimingMode> timing_override;
  uint32_t watchdog_override = 0;
  int substeps_override = 0;  // plant substeps per control period; 0 = the config's
  std::string faults_path;    // a fault schedule (YAML) armed in every scenario
  // CURVE: the daemon's key pair and the clients' public keys. Required when an endpoint
  // is not on loopback; with them every endpoint is encrypted and authenticated.
  std::string curve_key_path;
  std::string allow_path;
};

EmulatorConfig applyOverrides(EmulatorConfig config, const DaemonOptions& options);
// Refuses an endpoint off loopback without CURVE keys, and half a key configuration.
void checkAccessControl(const DaemonOptions& options);

// Returns the process exit code. Throws std::runtime_error before binding anything when
// an ipc endpoint's socket file is in use (naming the pid that holds it); a stale one is
// replaced. At exit only the socket files this daemon created are removed.
int runDaemon(const EmulatorConfig& config, const DaemonOptions& options, std::atomic<bool>& stop);

}  // namespace hil::emu
