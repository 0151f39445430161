#pragma once
// Starting and stopping the project's own processes (daemon, controller) from the
// client, the integration tests and the benchmarks.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hil {

class ChildProcess {
 public:
  // Starts `argv[0]` (a path) with the arguments; stdout/stderr go to `log_path` when
  // given, else they are inherited. Throws std::runtime_error if it cannot start.
  static ChildProcess start(const std::vector<std::string>& argv, const std::string& log_path = {});
  ChildProcess() = default;
  ChildProcess(ChildProcess&& o) noexcept;
  ChildProcess& operator=(ChildProcess&& o) noexcept;
  ~ChildProcess();  // SIGKILLs a process still running (after a stop signal: 10 s on)

  bool running();
  // The exit code (128 + signal if killed), or nothing if still running after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`. Returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  void signal(int sig);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// SIGINT and SIGTERM to this process are passed on to every child still running that
// ChildProcess started (the handler only calls kill(2)); the caller then sees its
// children end (a controller disables its drives first, a daemon removes its sockets),
// stops as after a failure and asks stopSignal() for its own exit code. After a stop
// signal ChildProcess::start refuses to start more.
void forwardStopSignals();
// The stop signal received (SIGINT, SIGTERM), 0 while none has been.
int stopSignal();

// Folder of the running executable (to find its sibling binaries).
std::string executableDir();

}  // namespace hil
