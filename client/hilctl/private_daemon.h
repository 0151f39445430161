#pragma once
// A daemon of hilctl's own, on loopback ipc endpoints named after hilctl's pid, for
// experiments run without --emulator. Stopped (SIGTERM) when this object goes.
#include <string>

#include "hil/util/child_process.h"

namespace hil::client {

class PrivateDaemon {
 public:
  PrivateDaemon(const std::string& emulator_binary, const std::string& config_path,
                const std::string& log_path);
  ~PrivateDaemon();
  const std::string& sessionEndpoint() const { return session_; }

 private:
  std::string drive_, session_;
  ChildProcess process_;
};

}  // namespace hil::client
