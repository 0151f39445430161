#pragma once
// What hil_arm::Session returns: a daemon's status and counters, its event log, a
// recording's state (hil-emulator's and hil-bridge's session channel, docs/PROTOCOL.md).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil_arm/types.h"

namespace hil_arm {

//! Error codes of the protocol (hil.v3.ErrorCode): Status::errors counts each.
inline constexpr size_t kErrorCodes = 16;

//! The daemon's state and counters (`hilctl status`); times [ns], masses [kg].
struct Status {
#define HIL_ARM_STATUS_FIELD(type, name, initial) type name = initial;
#include "hil_arm/status_fields.h"
  std::array<uint64_t, kErrorCodes> errors{};  // every typed error sent, by code
};

// One line of a server's event log (lease, watchdog, fault, scenario).
struct ServerEvent {
  uint64_t sequence = 0;  // from 1, in the order posted
  uint64_t step = 0;
  std::string text;
};

struct EventPage {
  std::vector<ServerEvent> events;
  uint64_t last_sequence = 0;  // ask after it next time
};

struct RecordingState {
  bool recording = false;
  std::string path;
  uint64_t entries = 0, bytes = 0;
  uint32_t part = 0;
  std::string part_path, stop_reason;
};

}  // namespace hil_arm
