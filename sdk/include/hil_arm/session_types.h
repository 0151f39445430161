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
  uint32_t protocol_version = kProtocolVersion;
  std::string robot_name;
  uint32_t joint_count = 0;
  TimingMode timing_mode = TimingMode::kLockstep;
  int64_t control_period_ns = 0;
  std::string drive_endpoint, telemetry_endpoint, emulator_config_path;
  uint64_t step = 0;
  int64_t emulator_time_ns = 0;
  bool controller_connected = false;
  std::string controller_name;
  bool drives_enabled = false;
  double payload_kg = 0.0;
  uint64_t commands_applied = 0, commands_rejected = 0;
  uint64_t late_periods = 0;  // realtime: periods that started after the next deadline
  uint64_t watchdog_trips = 0;
  uint64_t missed_periods = 0;        // periods without a valid command (what the watchdog counts)
  uint64_t commands_lost = 0;         // by the drive channel's faults
  uint64_t stale_deliveries = 0;      // reordered or duplicated commands the drives ignored
  double command_success_rate = 1.0;  // periods with a fresh command, of the last 100
  uint64_t malformed_messages = 0;
  uint64_t dropped_feedback = 0;  // frames a controller did not read in time
  bool recording = false;
  std::string recording_path;
  std::string recording_stop_reason;  // why the last recording stopped by itself
  bool recording_failed = false;      // on a write the disk refused
  uint32_t fault_word = 0;            // fault_bit, latched until a fault reset
  uint32_t faults_scheduled = 0;
  uint64_t restarts = 0;
  std::array<uint64_t, kErrorCodes> errors{};         // every typed error sent, by code
  uint64_t auth_refused = 0;                          // connections refused by the CURVE allow-list
  uint64_t session_replies_dropped = 0;               // requests of clients that did not read
  ServerKind server_kind = ServerKind::kUnspecified;  // hil-emulator or hil-bridge
  std::string drive_interface;                        // what the drives are (the Hello's)
  uint32_t watchdog_periods = 0;
  uint64_t io_errors = 0;  // hil-bridge: failed board reads and writes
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
