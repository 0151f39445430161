#include "hil/sdk/fault_text.h"

namespace hil::sdk {
namespace {

using hil_arm::ServerKind;
namespace fault_bit = hil_arm::fault_bit;

// A scheduled e-stop (or any fault of the emulator's schedule) lasts its window of
// emulated time; in lockstep that time moves only with commands, so the window does not
// pass while the drives wait for a reset: the schedule has to be cleared.
const char* kEstopWindow =
    "on the emulator a scheduled e-stop ends when emulated time passes its window (in "
    "lockstep time moves only with commands), or at once with `hilctl faults --clear`";
// The watchdog counts the server's periods without a valid command from this side.
const char* kWatchdogCause =
    "the watchdog tripped: the drive interface went its watchdog periods without a valid "
    "command, so this controller's commands came late or not at all (on a loaded machine "
    "give it a realtime priority: hil-controller --rt-priority)";

std::string anew(ServerKind server) {
  return server == ServerKind::kBridge
             ? std::string()
             : "; `hilctl reset` starts the emulated testbed anew without latches";
}

}  // namespace

std::string faultWordText(uint32_t w) {
  std::string s;
  if (w & fault_bit::kWatchdog) s += "watchdog, ";
  if (w & fault_bit::kDriveFault) s += "drive fault, ";
  if (w & fault_bit::kEstop) s += "emergency stop, ";
  return "fault word " + std::to_string(w) + " (" + (s.empty() ? "?" : s.substr(0, s.size() - 2)) +
         ")";
}

std::string howToClear(uint32_t w, ServerKind server) {
  const std::string cause = w & fault_bit::kEstop ? "the e-stop is released" : "its cause is gone";
  std::string text = "once " + cause +
                     ", a fault reset clears it (Robot::resetFaults, `hil-controller "
                     "--fault-reset`)" +
                     anew(server);
  if ((w & fault_bit::kEstop) && server != ServerKind::kBridge)
    text += std::string("; ") + kEstopWindow;
  if (w & fault_bit::kWatchdog) text = std::string(kWatchdogCause) + "; " + text;
  return text;
}

std::string whyStillLatched(uint32_t w, ServerKind server) {
  std::string text = "its cause persists";
  if (w & fault_bit::kEstop) {
    text +=
        server == ServerKind::kBridge ? "; release the e-stop" : std::string("; ") + kEstopWindow;
  }
  return text + anew(server);
}

}  // namespace hil::sdk
