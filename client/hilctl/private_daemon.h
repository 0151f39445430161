#pragma once
// A daemon of hilctl's own, on endpoints named after hilctl's pid, for experiments run
// without --emulator: its drive channel on the co-located fast path (shm://), unless
// HIL_PRIVATE_DRIVE=ipc asks for ZeroMQ ipc (to compare; the figures are the same bit for
// bit, only the wall time differs). Stopped (SIGTERM) when this object goes.
#include <string>
#include <vector>

#include "hil/util/child_process.h"

namespace hil::client {

//! The private daemon's drive endpoint for `base` (ipc://PATH-PREFIX): shm:// unless the
//! environment's HIL_PRIVATE_DRIVE says ipc (anything else is refused, naming it).
std::string privateDriveEndpoint(const std::string& base);

//! Which drive transport a private daemon gets: the default above, or ZeroMQ ipc always
//! (for a client that speaks raw ZeroMQ, as replay's byte-for-byte drive peer does).
enum class PrivateDrive { kDefault, kIpc };

class PrivateDaemon {
 public:
  // Its session and telemetry endpoints are ipc paths of this process's own, its drive
  // endpoint shm:// (or ipc, see above); `extra_args` go to hil-emulator.
  PrivateDaemon(const std::string& emulator_binary, const std::string& config_path,
                const std::string& log_path, const std::vector<std::string>& extra_args = {},
                PrivateDrive drive = PrivateDrive::kDefault);
  ~PrivateDaemon();
  const std::string& sessionEndpoint() const { return session_; }
  const std::string& driveEndpoint() const { return drive_; }
  const std::string& telemetryEndpoint() const { return telemetry_; }

 private:
  std::string drive_, session_, telemetry_;
  ChildProcess process_;
};

}  // namespace hil::client
