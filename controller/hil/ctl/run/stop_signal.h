#pragma once
// A stop asked for by a signal (SIGINT, SIGTERM). The handler only stores the signal's
// number; the run looks at it every cycle and ends as a normal end does: drives
// disabled, Goodbye, the log and the summary written. A wait it interrupts (EINTR)
// fails, and the run takes the same way out.
namespace hil::ctl {

// Installs the handler for SIGINT and SIGTERM (without SA_RESTART: waits end at once).
void installStopSignals();
// The signal that asked for the stop, 0 while none has.
int stopSignal();
// The exit code of a run stopped by `signal`: 128 + its number (130 SIGINT, 143 SIGTERM).
inline int stopExitCode(int signal) {
  return 128 + signal;
}

}  // namespace hil::ctl
