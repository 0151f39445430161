#pragma once
// A stop asked for by SIGINT or SIGTERM. While a StopSignals lives, those signals only
// store their number (installed without SA_RESTART: a wait they interrupt ends at once);
// a Robot looks at it every cycle and ends as at a normal end, drives off and the lease
// released, then throws Interrupted. Robot::control holds one while it runs; a program
// that owns its loop (Robot::step) holds its own. The previous handlers come back when
// the last one goes.
namespace hil_arm {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  //! The signal that asked for the stop, 0 while none has (or no StopSignals lives).
  static int received();
  //! The exit code of a program stopped by `signal`: 128 + its number (130, 143).
  static int exitCode(int signal) { return 128 + signal; }
};

}  // namespace hil_arm
