#pragma once
// A daemon of hilctl's own, on loopback ipc endpoints named after hilctl's pid, for
// experiments run without --emulator. Stopped (SIGTERM) when this object goes.
#include <string>
#include <vector>

#include "hil/util/child_process.h"

namespace hil::client {

class PrivateDaemon {
 public:
  // Its endpoints are ipc paths of this process's own; `extra_args` go to hil-emulator.
  PrivateDaemon(const std::string& emulator_binary, const std::string& config_path,
                const std::string& log_path, const std::vector<std::string>& extra_args = {});
  ~PrivateDaemon();
  const std::string& sessionEndpoint() const { return session_; }
  const std::string& driveEndpoint() const { return drive_; }
  const std::string& telemetryEndpoint() const { return telemetry_; }

 private:
  std::string drive_, session_, telemetry_;
  ChildProcess process_;
};

}  // namespace hil::client
