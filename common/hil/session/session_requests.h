#pragma once
// The session channel's requests and replies as plain types, as the drive side has its
// frames (hil/wire/frames.h): the channel (session_channel.h) converts hil.v3 to them and
// back (session_convert.h), so that a handler sees no protobuf. One alternative of
// Request per hil.v3.SessionRequest.request, one of Reply per SessionReply.reply.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "hil/faults/fault_catalogue.h"
#include "hil/session/session_types.h"
#include "hil/wire/error_code.h"

namespace hil::session {

// Each request's `kName` is its field name in hil.v3.SessionRequest.
struct StatusQuery {
  static constexpr const char* kName = "status";
};
struct ResetRequest {
  static constexpr const char* kName = "reset";
  std::vector<double> joint_position_rad;  // empty: the configured home pose
};
struct PayloadRequest {
  static constexpr const char* kName = "set_payload";
  double mass_kg = 0.0;  // 0 detaches
};
struct TruthQuery {
  static constexpr const char* kName = "ground_truth";
  bool history = false;
  uint64_t from_step = 0;
  uint32_t max_samples = 0;
};

// hil.v3.WrenchProfile as sent (the emulator checks it); kUnspecified also stands for a
// shape this side does not know.
enum class WrenchShape { kUnspecified, kNone, kConstant, kSinusoid, kSquare, kSteps, kTable };
struct WrenchPoint {
  double t_s = 0.0;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
};
struct WrenchSetting {
  WrenchShape shape = WrenchShape::kUnspecified;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  double frequency_hz = 0.0;
  int64_t start_time_ns = 0;
  double duration_s = 0.0;
  uint32_t step_count = 0;
  double step_duration_s = 0.0;
  uint32_t link = 0;  // 0: at the flange; i: link i (1-based)
  Eigen::Vector3d point_in_link_m = Eigen::Vector3d::Zero();
  std::vector<WrenchPoint> table;
};
struct WrenchRequest {
  static constexpr const char* kName = "set_wrench";
  WrenchSetting profile;
};
struct ProbeRequest {
  static constexpr const char* kName = "set_probe";
  bool enabled = false;
  uint32_t link = 0;  // 1-based
  Eigen::Vector3d point_in_link_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double range_m = 0.0;
  double noise_m = 0.0;
  bool noise_set = false;
  uint64_t seed = 0;
};
struct StartRecordingRequest {
  static constexpr const char* kName = "start_recording";
  std::string path;
  uint64_t max_size_bytes = 0;
  bool rotate = false;
  uint32_t keep_parts = 0;
};
struct StopRecordingRequest {
  static constexpr const char* kName = "stop_recording";
};
struct TelemetrySnapshotQuery {
  static constexpr const char* kName = "telemetry_snapshot";
};
struct LoadScenarioRequest {
  static constexpr const char* kName = "load_scenario";
  std::string emulator_config_path;
};
struct FaultScheduleRequest {
  static constexpr const char* kName = "set_fault_schedule";
  FaultScheduleText schedule;
};
struct EventsQuery {
  static constexpr const char* kName = "events";
  uint64_t after_sequence = 0;
};
struct RestoreSnapshotRequest {
  static constexpr const char* kName = "restore_snapshot";
  std::string state;
};

// std::monostate: the request carried none of these.
using Request = std::variant<std::monostate, StatusQuery, ResetRequest, PayloadRequest, TruthQuery,
                             WrenchRequest, ProbeRequest, StartRecordingRequest,
                             StopRecordingRequest, TelemetrySnapshotQuery, LoadScenarioRequest,
                             FaultScheduleRequest, EventsQuery, RestoreSnapshotRequest>;

// The request's field name ("reset", "set_payload", ...); "" for none.
inline const char* requestName(const Request& r) {
  return std::visit(
      [](const auto& q) -> const char* {
        if constexpr (requires { q.kName; }) return q.kName;
        return "";
      },
      r);
}

struct ResetReply {
  std::vector<double> joint_position_rad;
};
struct PayloadReply {
  double mass_kg = 0.0;
};
struct WrenchReply {
  WrenchSetting profile;  // as applied: the start resolved, the table left out
  uint32_t table_samples = 0;
};
struct ProbeReply {
  bool enabled = false;
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();  // robot base frame
};
struct TelemetrySnapshot {
  std::string telemetry_endpoint;
  std::vector<uint8_t> latest;  // a serialized hil.v3.PeriodRecord (empty before a period)
};
struct FaultScheduleReply {
  uint32_t scheduled = 0;
};

// std::monostate: nothing to say (the handler left the reply as it was).
using Reply = std::variant<std::monostate, DaemonStatus, ResetReply, PayloadReply, TruthPage,
                           WrenchReply, ProbeReply, RecordingState, TelemetrySnapshot, ScenarioInfo,
                           FaultScheduleReply, EventPage, WireError>;

// The reply's typed error, or null.
inline const WireError* errorOf(const Reply& r) {
  return std::get_if<WireError>(&r);
}

}  // namespace hil::session
