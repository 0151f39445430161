#include "hil/session/session_convert.h"

namespace hil {
namespace {

v3::TimingMode toWire(TimingMode m) {
  return m == TimingMode::kRealtime ? v3::TIMING_MODE_REALTIME : v3::TIMING_MODE_LOCKSTEP;
}

v3::ServerKind toWire(ServerKind k) {
  return k == ServerKind::kBridge     ? v3::SERVER_KIND_BRIDGE
         : k == ServerKind::kEmulator ? v3::SERVER_KIND_EMULATOR
                                      : v3::SERVER_KIND_UNSPECIFIED;
}

ServerKind fromWire(v3::ServerKind k) {
  return k == v3::SERVER_KIND_BRIDGE     ? ServerKind::kBridge
         : k == v3::SERVER_KIND_EMULATOR ? ServerKind::kEmulator
                                         : ServerKind::kUnspecified;
}

}  // namespace

void toProto(const DaemonStatus& s, v3::StatusReply* o) {
  o->set_protocol_version(s.protocol_version);
  o->set_robot_name(s.robot_name);
  o->set_joint_count(s.joint_count);
  o->set_timing_mode(toWire(s.timing_mode));
  o->set_control_period_ns(s.control_period_ns);
  o->set_drive_endpoint(s.drive_endpoint);
  o->set_telemetry_endpoint(s.telemetry_endpoint);
  o->set_emulator_config_path(s.emulator_config_path);
  o->set_step(s.step);
  o->set_emulator_time_ns(s.emulator_time_ns);
  o->set_controller_connected(s.controller_connected);
  o->set_controller_name(s.controller_name);
  o->set_drives_enabled(s.drives_enabled);
  o->set_payload_kg(s.payload_kg);
  o->set_commands_applied(s.commands_applied);
  o->set_commands_rejected(s.commands_rejected);
  o->set_late_periods(s.late_periods);
  o->set_watchdog_trips(s.watchdog_trips);
  o->set_missed_periods(s.missed_periods);
  o->set_commands_lost(s.commands_lost);
  o->set_stale_deliveries(s.stale_deliveries);
  o->set_command_success_rate(s.command_success_rate);
  o->set_malformed_messages(s.malformed_messages);
  o->set_dropped_feedback(s.dropped_feedback);
  o->set_recording(s.recording);
  o->set_recording_path(s.recording_path);
  o->set_recording_stop_reason(s.recording_stop_reason);
  o->set_recording_failed(s.recording_failed);
  o->set_fault_word(s.fault_word);
  o->set_faults_scheduled(s.faults_scheduled);
  o->set_restarts(s.restarts);
  for (size_t code = 0; code < kErrorCodeCount; ++code) {
    if (s.errors[code] == 0) continue;
    auto* e = o->add_errors();
    e->set_code(static_cast<v3::ErrorCode>(code));
    e->set_count(s.errors[code]);
  }
  o->set_auth_refused(s.auth_refused);
  o->set_session_replies_dropped(s.session_replies_dropped);
  o->set_server_kind(toWire(s.server_kind));
  o->set_drive_interface(s.drive_interface);
  o->set_watchdog_periods(s.watchdog_periods);
  o->set_io_errors(s.io_errors);
}

DaemonStatus fromProto(const v3::StatusReply& o) {
  DaemonStatus s;
  s.protocol_version = o.protocol_version();
  s.robot_name = o.robot_name();
  s.joint_count = o.joint_count();
  s.timing_mode =
      o.timing_mode() == v3::TIMING_MODE_REALTIME ? TimingMode::kRealtime : TimingMode::kLockstep;
  s.control_period_ns = o.control_period_ns();
  s.drive_endpoint = o.drive_endpoint();
  s.telemetry_endpoint = o.telemetry_endpoint();
  s.emulator_config_path = o.emulator_config_path();
  s.step = o.step();
  s.emulator_time_ns = o.emulator_time_ns();
  s.controller_connected = o.controller_connected();
  s.controller_name = o.controller_name();
  s.drives_enabled = o.drives_enabled();
  s.payload_kg = o.payload_kg();
  s.commands_applied = o.commands_applied();
  s.commands_rejected = o.commands_rejected();
  s.late_periods = o.late_periods();
  s.watchdog_trips = o.watchdog_trips();
  s.missed_periods = o.missed_periods();
  s.commands_lost = o.commands_lost();
  s.stale_deliveries = o.stale_deliveries();
  s.command_success_rate = o.command_success_rate();
  s.malformed_messages = o.malformed_messages();
  s.dropped_feedback = o.dropped_feedback();
  s.recording = o.recording();
  s.recording_path = o.recording_path();
  s.recording_stop_reason = o.recording_stop_reason();
  s.recording_failed = o.recording_failed();
  s.fault_word = o.fault_word();
  s.faults_scheduled = o.faults_scheduled();
  s.restarts = o.restarts();
  for (const auto& e : o.errors()) {
    const auto code = static_cast<size_t>(e.code());
    if (code < kErrorCodeCount) s.errors[code] = e.count();
  }
  s.auth_refused = o.auth_refused();
  s.session_replies_dropped = o.session_replies_dropped();
  s.server_kind = fromWire(o.server_kind());
  s.drive_interface = o.drive_interface();
  s.watchdog_periods = o.watchdog_periods();
  s.io_errors = o.io_errors();
  return s;
}

TruthPage fromProto(const v3::GroundTruthReply& g) {
  TruthPage p;
  p.next_step = g.next_step();
  p.oldest_available = g.oldest_available();
  p.more = g.more();
  p.joint_stiffness_nm_per_rad.assign(g.joint_stiffness_nm_per_rad().begin(),
                                      g.joint_stiffness_nm_per_rad().end());
  p.samples.reserve(static_cast<size_t>(g.samples_size()));
  for (const auto& s : g.samples()) {
    p.samples.push_back({s.step(),
                         s.time_ns(),
                         {s.link_position_rad().begin(), s.link_position_rad().end()},
                         {s.motor_position_rad().begin(), s.motor_position_rad().end()},
                         Eigen::Vector3d(s.flange_position_m().x(), s.flange_position_m().y(),
                                         s.flange_position_m().z())});
  }
  return p;
}

RecordingState fromProto(const v3::RecordingReply& r) {
  return {r.recording(), r.path(),      r.entries(),    r.bytes(),
          r.part(),      r.part_path(), r.stop_reason()};
}

EventPage fromProto(const v3::EventsReply& e) {
  EventPage p;
  p.last_sequence = e.last_sequence();
  p.events.reserve(static_cast<size_t>(e.events_size()));
  for (const auto& x : e.events()) p.events.push_back({x.sequence(), x.step(), x.text()});
  return p;
}

}  // namespace hil
