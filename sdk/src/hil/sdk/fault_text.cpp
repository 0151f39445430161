#include "hil/sdk/fault_text.h"

#include "hil_arm/types.h"

namespace hil::sdk {

std::string faultWordText(uint32_t w) {
  std::string s;
  if (w & hil_arm::fault_bit::kWatchdog) s += "watchdog, ";
  if (w & hil_arm::fault_bit::kDriveFault) s += "drive fault, ";
  if (w & hil_arm::fault_bit::kEstop) s += "emergency stop, ";
  return "fault word " + std::to_string(w) + " (" + (s.empty() ? "?" : s.substr(0, s.size() - 2)) +
         ")";
}

// A scheduled e-stop (or any fault of the emulator's schedule) lasts its window of
// emulated time; in lockstep that time moves only with commands, so the window does not
// pass while the drives wait for a reset: the schedule has to be cleared.
namespace {
const char* kEstopWindow =
    "an e-stop stays until it is released: on the emulator, a scheduled one ends when "
    "emulated time passes its window (in lockstep time moves only with commands), or at "
    "once with `hilctl faults --clear`";
}

std::string howToClear(uint32_t w) {
  const std::string cause =
      w & hil_arm::fault_bit::kEstop ? "the e-stop is released" : "its cause is gone";
  return "once " + cause +
         ", a fault reset clears it (Robot::resetFaults, `hil-controller --fault-reset`); "
         "`hilctl reset` starts the emulated testbed anew without latches" +
         (w & hil_arm::fault_bit::kEstop ? std::string("; ") + kEstopWindow : std::string());
}

std::string whyStillLatched(uint32_t w) {
  return std::string("its cause persists; ") +
         (w & hil_arm::fault_bit::kEstop ? kEstopWindow : "") +
         (w & hil_arm::fault_bit::kEstop ? "; " : "") +
         "`hilctl reset` starts the emulated testbed anew without latches";
}

}  // namespace hil::sdk
