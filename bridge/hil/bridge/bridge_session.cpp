#include "hil/bridge/bridge_session.h"

#include "hil/session/server_status.h"
#include "hil/session/session_convert.h"

namespace hil::bridge {

void BridgeSession::execute(session::SessionExchange& x) {
  switch (x.request.request_case()) {
    case v3::SessionRequest::kStatus:
      return serveStatus(*x.reply.mutable_status());
    case v3::SessionRequest::kEvents:
      return session::serveEvents(events_, x.request.events(), *x.reply.mutable_events());
    case v3::SessionRequest::REQUEST_NOT_SET:
      return session::setError(x.reply, ErrorCode::kUnknownMessage,
                               "session request carries no known request");
    default:
      break;
  }
  // The oneof's field name: "reset", "set_payload", "ground_truth", ...
  const auto* field = v3::SessionRequest::descriptor()->FindFieldByNumber(
      static_cast<int>(x.request.request_case()));
  session::setError(x.reply, ErrorCode::kUnimplemented,
                    (field ? field->name() : std::string("this request")) +
                        " is not served by a bridge: hil-bridge drives real hardware and "
                        "serves status and events only");
}

void BridgeSession::serveStatus(v3::StatusReply& out) const {
  const HardwareCounters& c = drive_.counters();
  DaemonStatus s;
  s.server_kind = ServerKind::kBridge;
  s.robot_name = config_.robot_name;
  s.joint_count = static_cast<uint32_t>(config_.joints.size());
  s.timing_mode = config_.timing_mode;
  s.control_period_ns = config_.control_period_ns;
  s.watchdog_periods = config_.watchdog_periods;
  s.drive_endpoint = stats_.drive_endpoint;
  s.emulator_config_path = config_.file;
  s.drive_interface = drive_.handshake().drive_interface;
  s.step = drive_.periodCount();
  s.emulator_time_ns = drive_.feedback().drive_time_ns;
  session::fillServerStatus(server_, counters_, s);
  s.drives_enabled = drive_.enabled();
  s.commands_applied = c.commands_applied;
  s.commands_rejected = c.commands_rejected;
  s.late_periods = stats_.late_periods;
  s.watchdog_trips = c.watchdog_trips;
  s.missed_periods = c.missed_periods;
  s.io_errors = c.io_errors;
  s.fault_word = drive_.faultWord();
  s.auth_refused = stats_.auth_refused.load(std::memory_order_relaxed);
  s.command_success_rate = drive_.commandSuccessRate();
  toProto(s, &out);
}

}  // namespace hil::bridge
