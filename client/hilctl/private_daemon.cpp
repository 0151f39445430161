#include "hilctl/private_daemon.h"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "hil/session/session_client.h"

namespace hil::client {

std::string privateDriveEndpoint(const std::string& base) {
  const char* env = std::getenv("HIL_PRIVATE_DRIVE");
  const std::string choice = env == nullptr ? "" : env;
  if (choice == "ipc") return base + "-drive";
  if (!choice.empty() && choice != "shm") {
    throw std::runtime_error("HIL_PRIVATE_DRIVE=" + choice + ": give shm (the default) or ipc");
  }
  return "shm://" + base.substr(base.rfind('/') + 1) + "-drive";
}

PrivateDaemon::PrivateDaemon(const std::string& binary, const std::string& config,
                             const std::string& log_path,
                             const std::vector<std::string>& extra_args, PrivateDrive drive) {
  static int count = 0;  // a process may run more than one, one after the other
  const std::string base =
      "ipc:///tmp/hilctl-" + std::to_string(getpid()) + "-" + std::to_string(++count);
  drive_ = drive == PrivateDrive::kIpc ? base + "-drive" : privateDriveEndpoint(base);
  session_ = base + "-session";
  telemetry_ = base + "-telemetry";
  std::vector<std::string> argv{binary,      "--config", config,        "--drive", drive_,
                                "--session", session_,   "--telemetry", telemetry_};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  process_ = ChildProcess::start(argv, log_path);
  zmq::context_t ctx(1);
  session::SessionClient probe(ctx, session_, std::chrono::milliseconds(200));
  for (int attempt = 0; attempt < 50; ++attempt) {
    if (auto code = process_.wait(std::chrono::milliseconds(0))) {
      throw std::runtime_error("the private hil-emulator exited at start-up with code " +
                               std::to_string(*code) + " (see " + log_path + ")");
    }
    try {
      probe.status();
      return;
    } catch (const session::SessionTimeout&) {
    }
  }
  throw std::runtime_error("the private hil-emulator did not answer within 10 s (see " + log_path +
                           ")");
}

PrivateDaemon::~PrivateDaemon() {
  process_.stop();
}

}  // namespace hil::client
