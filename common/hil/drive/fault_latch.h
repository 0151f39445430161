#pragma once
// The drive interface's latched faults and the one rule that clears them. A tripped
// watchdog, a drive fault and a pressed e-stop each latch. Only a command with
// fault_reset clears a latch, and only once its cause is gone (the fault's window has
// passed, the e-stop is released; for the watchdog the resetting command is itself the
// valid command it missed). A new controller session (Hello, Goodbye) never clears one:
// it reads the latched word in the handshake and must reset. The testbed powered up
// anew (a session reset, an emulated restart) starts with none.
#include <array>
#include <cstdint>

#include "hil/wire/frames.h"

namespace hil::drive {

class FaultLatch {
 public:
  void tripWatchdog() { watchdog_ = true; }
  void latchDriveFault(int joint) { drive_fault_[static_cast<size_t>(joint)] = true; }
  void latchEstop() { estop_ = true; }
  // A command with fault_reset: `drive_fault_active` and `estop_pressed` are the causes
  // still present.
  void reset(const std::array<bool, kMaxJoints>& drive_fault_active, bool estop_pressed) {
    watchdog_ = false;
    for (size_t k = 0; k < drive_fault_.size(); ++k) {
      if (!drive_fault_active[k]) drive_fault_[k] = false;
    }
    if (!estop_pressed) estop_ = false;
  }
  void powerUp() { *this = FaultLatch{}; }

  bool watchdog() const { return watchdog_; }
  bool driveFault(int joint) const { return drive_fault_[static_cast<size_t>(joint)]; }
  bool estop() const { return estop_; }
  uint32_t word() const {
    uint32_t w = watchdog_ ? fault_bit::kWatchdog : 0u;
    for (bool f : drive_fault_) w |= f ? fault_bit::kDriveFault : 0u;
    return w | (estop_ ? fault_bit::kEstop : 0u);
  }

 private:
  bool watchdog_ = false;
  std::array<bool, kMaxJoints> drive_fault_{};
  bool estop_ = false;
};

}  // namespace hil::drive
