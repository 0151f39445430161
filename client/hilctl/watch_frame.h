#pragma once
// What `hilctl watch` shows of a running daemon, one frame per poll: its status and,
// when the daemon has one, the latest ground-truth sample (hil-bridge has none), and the
// events its log posted since the last frame. Plain text, as a block for a terminal or as
// one line for a pipe.
#include <optional>
#include <string>
#include <vector>

#include "hil/session/session_types.h"

namespace hil::client {

struct WatchFrame {
  DaemonStatus status;
  std::optional<TruthState> truth;        // none before the first period, none from a bridge
  std::vector<ServerEvent> new_events;    // posted since the last frame, oldest first
  std::optional<ServerEvent> last_event;  // the newest one seen so far
};

// The fault word's latched bits by name ("watchdog|drive fault"), "none" when clear.
std::string faultBitNames(uint32_t fault_word);
// Several lines, for a terminal that redraws them in place; ends with a newline.
std::string watchBlock(const WatchFrame& frame);
// One line (no newline), for a pipe or a log: `key=value` fields.
std::string watchLine(const WatchFrame& frame);

}  // namespace hil::client
