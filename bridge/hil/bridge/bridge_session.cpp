#include "hil/bridge/bridge_session.h"

#include "hil/session/server_status.h"

namespace hil::bridge {

void BridgeSession::execute(session::SessionExchange& x) {
  if (std::holds_alternative<session::StatusQuery>(x.request)) {
    x.reply = status();
  } else if (const auto* q = std::get_if<session::EventsQuery>(&x.request)) {
    x.reply = session::serveEvents(events_, q->after_sequence);
  } else if (std::holds_alternative<std::monostate>(x.request)) {
    session::setError(x.reply, ErrorCode::kUnknownMessage,
                      "session request carries no known request");
  } else {
    session::setError(x.reply, ErrorCode::kUnimplemented,
                      std::string(session::requestName(x.request)) +
                          " is not served by a bridge: hil-bridge drives real hardware and "
                          "serves status and events only");
  }
}

DaemonStatus BridgeSession::status() const {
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
  return s;
}

}  // namespace hil::bridge
