#include "hil/session/request_convert.h"

#include "hil/session/fault_convert.h"
#include "hil/session/session_convert.h"

namespace hil::session {
namespace {

Eigen::Vector3d plain(const v3::Vector3& v) {
  return {v.x(), v.y(), v.z()};
}

void toWire(const Eigen::Vector3d& v, v3::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

WrenchShape plain(v3::WrenchProfile::Shape s) {
  switch (s) {
    case v3::WrenchProfile::SHAPE_NONE:
      return WrenchShape::kNone;
    case v3::WrenchProfile::SHAPE_CONSTANT:
      return WrenchShape::kConstant;
    case v3::WrenchProfile::SHAPE_SINUSOID:
      return WrenchShape::kSinusoid;
    case v3::WrenchProfile::SHAPE_SQUARE:
      return WrenchShape::kSquare;
    case v3::WrenchProfile::SHAPE_STEPS:
      return WrenchShape::kSteps;
    case v3::WrenchProfile::SHAPE_TABLE:
      return WrenchShape::kTable;
    default:
      return WrenchShape::kUnspecified;
  }
}

ProbeRequest plain(const v3::SetProbeRequest& p) {
  return {.enabled = p.enabled(),
          .link = p.link(),
          .point_in_link_m = plain(p.point_in_link_m()),
          .axis = plain(p.axis()),
          .range_m = p.range_m(),
          .noise_m = p.noise_m(),
          .noise_set = p.noise_set(),
          .seed = p.seed()};
}

StartRecordingRequest plain(const v3::StartRecordingRequest& r) {
  return {.path = r.path(),
          .max_size_bytes = r.max_size_bytes(),
          .rotate = r.rotate(),
          .keep_parts = r.keep_parts()};
}

// The replies one by one (std::visit's overloads).
struct ReplyWriter {
  v3::SessionReply* out;
  void operator()(std::monostate) const {}
  void operator()(const DaemonStatus& s) const { hil::toProto(s, out->mutable_status()); }
  void operator()(const ResetReply& r) const {
    out->mutable_reset()->mutable_joint_position_rad()->Add(r.joint_position_rad.begin(),
                                                            r.joint_position_rad.end());
  }
  void operator()(const PayloadReply& p) const { out->mutable_payload()->set_mass_kg(p.mass_kg); }
  void operator()(const TruthPage& p) const;
  void operator()(const WrenchReply& w) const {
    toProto(w.profile, out->mutable_wrench()->mutable_profile());
    out->mutable_wrench()->set_table_samples(w.table_samples);
  }
  void operator()(const ProbeReply& p) const {
    out->mutable_probe()->set_enabled(p.enabled);
    if (p.enabled) toWire(p.target_m, out->mutable_probe()->mutable_target_m());
  }
  void operator()(const RecordingState& r) const;
  void operator()(const TelemetrySnapshot& t) const;
  void operator()(const ScenarioInfo& s) const {
    auto* o = out->mutable_scenario();
    o->set_emulator_config_path(s.emulator_config_path);
    o->set_robot_name(s.robot);
    o->set_joint_count(s.joints);
  }
  void operator()(const FaultScheduleReply& f) const {
    out->mutable_fault_schedule()->set_scheduled(f.scheduled);
  }
  void operator()(const EventPage& p) const;
  void operator()(const WireError& e) const {
    out->mutable_error()->set_code(static_cast<v3::ErrorCode>(e.code));
    out->mutable_error()->set_message(e.message);
  }
};

void ReplyWriter::operator()(const TruthPage& p) const {
  auto* o = out->mutable_ground_truth();
  o->set_next_step(p.next_step);
  o->set_oldest_available(p.oldest_available);
  o->set_more(p.more);
  for (double k : p.joint_stiffness_nm_per_rad) o->add_joint_stiffness_nm_per_rad(k);
  o->mutable_samples()->Reserve(static_cast<int>(p.samples.size()));
  for (const TruthState& t : p.samples) {
    auto* s = o->add_samples();
    s->set_step(t.step);
    s->set_time_ns(t.time_ns);
    s->mutable_link_position_rad()->Add(t.link_position_rad.begin(), t.link_position_rad.end());
    s->mutable_motor_position_rad()->Add(t.motor_position_rad.begin(), t.motor_position_rad.end());
    toWire(t.flange_position_m, s->mutable_flange_position_m());
  }
}

void ReplyWriter::operator()(const RecordingState& r) const {
  auto* o = out->mutable_recording();
  o->set_recording(r.recording);
  o->set_path(r.path);
  o->set_entries(r.entries);
  o->set_bytes(r.bytes);
  o->set_part(r.part);
  o->set_part_path(r.part_path);
  o->set_stop_reason(r.stop_reason);
}

void ReplyWriter::operator()(const TelemetrySnapshot& t) const {
  auto* o = out->mutable_telemetry_snapshot();
  o->set_telemetry_endpoint(t.telemetry_endpoint);
  if (!t.latest.empty() &&
      !o->mutable_latest()->ParseFromArray(t.latest.data(), static_cast<int>(t.latest.size()))) {
    (*this)(WireError{ErrorCode::kInternal, "the latest period record does not parse"});
  }
}

void ReplyWriter::operator()(const EventPage& p) const {
  auto* o = out->mutable_events();
  for (const ServerEvent& e : p.events) {
    auto* x = o->add_events();
    x->set_sequence(e.sequence);
    x->set_step(e.step);
    x->set_text(e.text);
  }
  o->set_last_sequence(p.last_sequence);
}

}  // namespace

void toProto(const WrenchSetting& w, v3::WrenchProfile* out) {
  static constexpr v3::WrenchProfile::Shape kShapes[] = {
      v3::WrenchProfile::SHAPE_UNSPECIFIED, v3::WrenchProfile::SHAPE_NONE,
      v3::WrenchProfile::SHAPE_CONSTANT,    v3::WrenchProfile::SHAPE_SINUSOID,
      v3::WrenchProfile::SHAPE_SQUARE,      v3::WrenchProfile::SHAPE_STEPS,
      v3::WrenchProfile::SHAPE_TABLE};
  out->set_shape(kShapes[static_cast<size_t>(w.shape)]);
  toWire(w.force_n, out->mutable_force_n());
  out->set_frequency_hz(w.frequency_hz);
  out->set_start_time_ns(w.start_time_ns);
  out->set_duration_s(w.duration_s);
  out->set_step_count(w.step_count);
  out->set_step_duration_s(w.step_duration_s);
  out->set_link(w.link);
  toWire(w.point_in_link_m, out->mutable_point_in_link_m());
  for (const WrenchPoint& s : w.table) {
    auto* o = out->add_table();
    o->set_t_s(s.t_s);
    toWire(s.force_n, o->mutable_force_n());
  }
}

WrenchSetting fromProto(const v3::WrenchProfile& p) {
  WrenchSetting w{.shape = plain(p.shape()),
                  .force_n = plain(p.force_n()),
                  .frequency_hz = p.frequency_hz(),
                  .start_time_ns = p.start_time_ns(),
                  .duration_s = p.duration_s(),
                  .step_count = p.step_count(),
                  .step_duration_s = p.step_duration_s(),
                  .link = p.link(),
                  .point_in_link_m = plain(p.point_in_link_m()),
                  .table = {}};
  w.table.reserve(static_cast<size_t>(p.table_size()));
  for (const auto& s : p.table()) w.table.push_back({s.t_s(), plain(s.force_n())});
  return w;
}

Request fromProto(const v3::SessionRequest& r) {
  using C = v3::SessionRequest;
  switch (r.request_case()) {
    case C::kStatus:
      return StatusQuery{};
    case C::kReset:
      return ResetRequest{
          {r.reset().joint_position_rad().begin(), r.reset().joint_position_rad().end()}};
    case C::kSetPayload:
      return PayloadRequest{.mass_kg = r.set_payload().mass_kg()};
    case C::kGroundTruth:
      return TruthQuery{.history = r.ground_truth().history(),
                        .from_step = r.ground_truth().from_step(),
                        .max_samples = r.ground_truth().max_samples()};
    case C::kSetWrench:
      return WrenchRequest{fromProto(r.set_wrench().profile())};
    case C::kSetProbe:
      return plain(r.set_probe());
    case C::kStartRecording:
      return plain(r.start_recording());
    case C::kStopRecording:
      return StopRecordingRequest{};
    case C::kTelemetrySnapshot:
      return TelemetrySnapshotQuery{};
    case C::kLoadScenario:
      return LoadScenarioRequest{r.load_scenario().emulator_config_path()};
    case C::kSetFaultSchedule:
      return FaultScheduleRequest{hil::fromProto(r.set_fault_schedule())};
    case C::kEvents:
      return EventsQuery{.after_sequence = r.events().after_sequence()};
    case C::kRestoreSnapshot:
      return RestoreSnapshotRequest{r.restore_snapshot().state()};
    case C::REQUEST_NOT_SET:
      break;
  }
  return std::monostate{};
}

void toProto(const Reply& r, v3::SessionReply* out) {
  std::visit(ReplyWriter{out}, r);
}

}  // namespace hil::session
