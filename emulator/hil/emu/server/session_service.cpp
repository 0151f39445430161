#include "hil/emu/server/session_service.h"

#include <algorithm>

#include "hil/session/server_status.h"
#include "hil/session/session_convert.h"
#include "hil/session/fault_convert.h"

namespace hil::emu {
namespace {

using session::setError;

bool changesTheEmulator(v3::SessionRequest::RequestCase c) {
  switch (c) {
    case v3::SessionRequest::kReset:
    case v3::SessionRequest::kSetPayload:
    case v3::SessionRequest::kSetWrench:
    case v3::SessionRequest::kSetProbe:
    case v3::SessionRequest::kSetFaultSchedule:
    case v3::SessionRequest::kRestoreSnapshot:
      return true;
    default:
      return false;
  }
}

}  // namespace

void SessionService::execute(SessionExchange& x) {
  serve(x);
  if (changesTheEmulator(x.request.request_case())) {
    const bool ok = !x.reply.has_error();
    telemetry_->onSession(x.body, ok, ok ? "" : x.reply.error().message());
  }
}

void SessionService::serve(SessionExchange& x) {
  const v3::SessionRequest& req = x.request;
  v3::SessionReply& rep = x.reply;
  switch (req.request_case()) {
    case v3::SessionRequest::kStatus:
      return serveStatus(*rep.mutable_status());
    case v3::SessionRequest::kReset:
      return serveReset(req.reset(), rep);
    case v3::SessionRequest::kSetPayload: {
      WireError e;
      if (!core_->setPayload(req.set_payload().mass_kg(), &e))
        return setError(rep, e.code, e.message);
      rep.mutable_payload()->set_mass_kg(core_->payload());
      return;
    }
    case v3::SessionRequest::kGroundTruth:
      return serveGroundTruth(req.ground_truth(), rep);
    case v3::SessionRequest::kSetWrench:
      return serveWrench(x);
    case v3::SessionRequest::kSetProbe:
      return serveProbe(req.set_probe(), rep);
    case v3::SessionRequest::kStartRecording:
      return serveStartRecording(req.start_recording(), rep);
    case v3::SessionRequest::kStopRecording:
      telemetry_->stopRecording();
      return fillRecording(*rep.mutable_recording());
    case v3::SessionRequest::kSetFaultSchedule:
      return serveFaultSchedule(req.set_fault_schedule(), rep);
    case v3::SessionRequest::kLoadScenario:
      return serveLoadScenario(req.load_scenario(), rep);
    case v3::SessionRequest::kTelemetrySnapshot:
      return serveTelemetrySnapshot(rep);
    case v3::SessionRequest::kRestoreSnapshot:
      return serveRestoreSnapshot(req.restore_snapshot(), rep);
    case v3::SessionRequest::kEvents:
      if (!events_) break;
      return session::serveEvents(*events_, req.events(), *rep.mutable_events());
    case v3::SessionRequest::REQUEST_NOT_SET:
      break;
  }
  setError(rep, ErrorCode::kUnknownMessage, "session request carries no known request");
}

void SessionService::serveStatus(v3::StatusReply& out) const {
  const auto& cfg = core_->config();
  const CoreCounters& c = core_->counters();
  DaemonStatus s;
  s.robot_name = cfg.plant.robot.name;
  s.joint_count = static_cast<uint32_t>(core_->dof());
  s.timing_mode = cfg.timing_mode;
  s.control_period_ns = cfg.control_period_ns;
  s.drive_endpoint = drive_->endpoint();
  s.telemetry_endpoint = telemetry_->endpoint();
  s.emulator_config_path = telemetry_->configPath();
  s.step = core_->state().step;
  s.emulator_time_ns = core_->state().time_ns;
  session::fillServerStatus(drive_->server, counters_, s);
  s.server_kind = ServerKind::kEmulator;
  s.drive_interface = core_->handshake().drive_interface;
  s.watchdog_periods = cfg.watchdog_periods;
  s.drives_enabled = core_->drivesEnabled();
  s.payload_kg = core_->payload();
  s.commands_applied = c.commands_applied;
  s.commands_rejected = c.commands_rejected;
  s.late_periods = stats_.late_periods;
  s.watchdog_trips = c.watchdog_trips;
  s.missed_periods = c.missed_periods;
  s.commands_lost = core_->commandsLost();
  s.stale_deliveries = core_->staleDeliveries();
  s.command_success_rate = core_->commandSuccessRate();
  s.recording = telemetry_->recorder().active();
  s.recording_path = telemetry_->recorder().path();
  s.recording_stop_reason = telemetry_->recorder().stopReason();
  s.recording_failed = telemetry_->recorder().failed();
  s.fault_word = core_->faultWord();
  s.faults_scheduled = static_cast<uint32_t>(core_->faultCount());
  s.restarts = c.restarts;
  s.auth_refused = stats_.auth_refused.load(std::memory_order_relaxed);
  toProto(s, &out);
}

void SessionService::serveReset(const v3::ResetRequest& req, v3::SessionReply& rep) {
  const std::vector<double> q(req.joint_position_rad().begin(), req.joint_position_rad().end());
  WireError e;
  if (!core_->validateJointPositions(q, e)) return setError(rep, e.code, e.message);
  for (double v : core_->reset(q)) rep.mutable_reset()->add_joint_position_rad(v);
  if (events_) events_->post(EventKind::kScenario, core_->state().step, "reset");
}

// The page is copied here as plain samples (the loop's share: a memcpy); the session
// thread builds the protobuf from it.
void SessionService::serveGroundTruth(const v3::GroundTruthRequest& g, v3::SessionReply& rep) {
  SessionJob& job = job_;
  const TruthHistory& h = core_->history();
  auto* out = rep.mutable_ground_truth();
  out->set_oldest_available(h.oldest());
  job.truth_joints = core_->dof();
  for (int i = 0; i < core_->dof(); ++i) {
    out->add_joint_stiffness_nm_per_rad(
        core_->plantModel().joints[static_cast<size_t>(i)].stiffness);
  }
  if (!g.history()) {
    job.truth.push_back(h.at(h.newest()));
    out->set_next_step(h.newest() + 1);
    return;
  }
  if (!h.empty() && g.from_step() < h.oldest()) {
    return setError(rep, ErrorCode::kHistoryLost,
                    "ground truth from step " + std::to_string(g.from_step()) +
                        " was overwritten; the oldest stored step is " +
                        std::to_string(h.oldest()));
  }
  const uint32_t limit = std::min(g.max_samples() == 0 ? kMaxTruthSamplesPerReply : g.max_samples(),
                                  kMaxTruthSamplesPerReply);
  uint64_t step = g.from_step();
  for (uint32_t k = 0; k < limit && !h.empty() && step <= h.newest(); ++k, ++step) {
    job.truth.push_back(h.at(step));
  }
  out->set_next_step(step);
  out->set_more(!h.empty() && step <= h.newest());
}

void SessionService::serveWrench(SessionExchange& x) {
  const auto& p = x.request.set_wrench().profile();
  if (!job_.wrench_ok) return setError(x.reply, job_.wrench_error.code, job_.wrench_error.message);
  const auto samples = static_cast<uint32_t>(job_.wrench.table.size());
  WireError e;
  const int64_t start = core_->setWrench(std::move(job_.wrench), e);
  if (start < 0) return setError(x.reply, e.code, e.message);
  auto* out = x.reply.mutable_wrench()->mutable_profile();
  *out = p;
  out->clear_table();  // the client has it; the reply says how many were taken
  out->set_start_time_ns(start);
  x.reply.mutable_wrench()->set_table_samples(samples);
}

// Translation only: the core checks the setting.
void SessionService::serveProbe(const v3::SetProbeRequest& p, v3::SessionReply& rep) {
  if (!p.enabled()) {
    core_->removeProbe();
    rep.mutable_probe()->set_enabled(false);
    return;
  }
  ProbeSetting s;
  s.enabled = true;
  s.link = static_cast<int>(std::min<uint32_t>(p.link(), 1000)) - 1;  // no overflow
  s.point_in_link = {p.point_in_link_m().x(), p.point_in_link_m().y(), p.point_in_link_m().z()};
  s.axis = Eigen::Vector3d(p.axis().x(), p.axis().y(), p.axis().z());
  s.range_m = p.range_m() == 0.0 ? 1.25e-3 : p.range_m();
  s.noise_m = p.noise_set() ? p.noise_m() : 2e-8;
  s.seed = p.seed();
  Eigen::Vector3d at;
  WireError e;
  if (!core_->setProbe(s, at, e)) return setError(rep, e.code, e.message);
  auto* out = rep.mutable_probe();
  out->set_enabled(true);
  out->mutable_target_m()->set_x(at.x());
  out->mutable_target_m()->set_y(at.y());
  out->mutable_target_m()->set_z(at.z());
}

void SessionService::serveStartRecording(const v3::StartRecordingRequest& req,
                                         v3::SessionReply& rep) {
  const std::string& path = req.path();
  if (path.empty() || path.size() > 4096) {
    return setError(rep, ErrorCode::kInvalidArgument, "recording needs a file path");
  }
  if (telemetry_->recorder().active()) {
    return setError(rep, ErrorCode::kInvalidArgument,
                    "already recording to " + telemetry_->recorder().path());
  }
  try {
    telemetry_->startRecording(path, {req.max_size_bytes(), req.rotate(), req.keep_parts()});
  } catch (const std::exception& e) {
    return setError(rep, ErrorCode::kInvalidArgument, e.what());
  }
  fillRecording(*rep.mutable_recording());
}

void SessionService::serveFaultSchedule(const v3::SetFaultScheduleRequest& req,
                                        v3::SessionReply& rep) {
  WireError e;
  if (!core_->setFaultSchedule(fromProto(req), e)) return setError(rep, e.code, e.message);
  rep.mutable_fault_schedule()->set_scheduled(static_cast<uint32_t>(core_->faultCount()));
}

// The core checks that the snapshot fits (hil/emu/server/emulator_core_snapshot.cpp).
void SessionService::serveRestoreSnapshot(const v3::RestoreSnapshotRequest& req,
                                          v3::SessionReply& rep) {
  const std::string& s = req.state();
  WireError e;
  if (!core_->restore({reinterpret_cast<const uint8_t*>(s.data()), s.size()}, e)) {
    return setError(rep, e.code, e.message);
  }
  if (events_) events_->post(EventKind::kScenario, core_->state().step, "snapshot restored");
  serveStatus(*rep.mutable_status());
}

void SessionService::serveLoadScenario(const v3::LoadScenarioRequest& req, v3::SessionReply& rep) {
  const std::string& path = req.emulator_config_path();
  if (path.empty() || !loader_) {
    return setError(rep, ErrorCode::kInvalidArgument,
                    "load_scenario needs an emulator config path");
  }
  try {
    loader_(path);
  } catch (const ScenarioRefused& e) {
    return setError(rep, e.code(), e.what());
  }
  auto* out = rep.mutable_scenario();
  out->set_emulator_config_path(path);
  out->set_robot_name(core_->config().plant.robot.name);
  out->set_joint_count(static_cast<uint32_t>(core_->dof()));
}

void SessionService::serveTelemetrySnapshot(v3::SessionReply& rep) const {
  auto* out = rep.mutable_telemetry_snapshot();
  out->set_telemetry_endpoint(telemetry_->endpoint());
  const auto bytes = telemetry_->latest();
  if (!bytes.empty() &&
      !out->mutable_latest()->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    setError(rep, ErrorCode::kInternal, "the latest period record does not parse");
  }
}

void SessionService::fillRecording(v3::RecordingReply& r) const {
  const Recorder& rec = telemetry_->recorder();
  r.set_recording(rec.active());
  r.set_path(rec.path());
  r.set_entries(rec.entries());
  r.set_bytes(rec.bytes());
  r.set_part(rec.part());
  r.set_part_path(rec.partPath());
  r.set_stop_reason(rec.stopReason());
}

}  // namespace hil::emu
