#include "hil/emu/server/session_service.h"

#include <algorithm>

#include "hil/session/server_status.h"

namespace hil::emu {
namespace {

using session::setError;

bool changesTheEmulator(const session::Request& r) {
  return std::holds_alternative<session::ResetRequest>(r) ||
         std::holds_alternative<session::PayloadRequest>(r) ||
         std::holds_alternative<session::WrenchRequest>(r) ||
         std::holds_alternative<session::ProbeRequest>(r) ||
         std::holds_alternative<session::FaultScheduleRequest>(r) ||
         std::holds_alternative<session::RestoreSnapshotRequest>(r);
}

}  // namespace

void SessionService::execute(SessionExchange& x) {
  std::visit([&](const auto& request) { serve(request, x.reply); }, x.request);
  if (changesTheEmulator(x.request)) {
    const WireError* e = session::errorOf(x.reply);
    telemetry_->onSession(x.body, !e, e ? e->message : "");
  }
}

void SessionService::serve(std::monostate, session::Reply& rep) {
  setError(rep, ErrorCode::kUnknownMessage, "session request carries no known request");
}

void SessionService::serve(const session::PayloadRequest& req, session::Reply& rep) {
  WireError e;
  if (!core_->setPayload(req.mass_kg, e)) return setError(rep, e.code, e.message);
  rep = session::PayloadReply{core_->payload()};
}

void SessionService::serve(const session::StopRecordingRequest&, session::Reply& rep) {
  telemetry_->stopRecording();
  rep = recordingState();
}

void SessionService::serve(const session::EventsQuery& req, session::Reply& rep) {
  if (!events_) return serve(std::monostate{}, rep);
  rep = session::serveEvents(*events_, req.after_sequence);
}

DaemonStatus SessionService::status() const {
  const auto& cfg = core_->config();
  const CoreCounters& c = core_->counters();
  DaemonStatus s;
  s.robot_name = cfg.plant.robot.name;
  s.joint_count = static_cast<uint32_t>(core_->dof());
  s.timing_mode = cfg.timing_mode;
  s.control_period_ns = cfg.plant.period_ns;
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
  return s;
}

void SessionService::serve(const session::ResetRequest& req, session::Reply& rep) {
  WireError e;
  if (!core_->validateJointPositions(req.joint_position_rad, e)) {
    return setError(rep, e.code, e.message);
  }
  rep = session::ResetReply{core_->reset(req.joint_position_rad)};
  if (events_) events_->post(EventKind::kScenario, core_->state().step, "reset");
}

// The page is copied here as plain samples (the loop's share: a memcpy); the session
// thread builds the reply's samples from it.
void SessionService::serve(const session::TruthQuery& g, session::Reply& rep) {
  SessionJob& job = job_;
  const TruthHistory& h = core_->history();
  TruthPage page;
  page.oldest_available = h.oldest();
  job.truth_joints = core_->dof();
  for (int i = 0; i < core_->dof(); ++i) {
    page.joint_stiffness_nm_per_rad.push_back(
        core_->plantModel().joints[static_cast<size_t>(i)].stiffness);
  }
  if (!g.history) {
    job.truth.push_back(h.at(h.newest()));
    page.next_step = h.newest() + 1;
    rep = std::move(page);
    return;
  }
  if (!h.empty() && g.from_step < h.oldest()) {
    return setError(rep, ErrorCode::kHistoryLost,
                    "ground truth from step " + std::to_string(g.from_step) +
                        " was overwritten; the oldest stored step is " +
                        std::to_string(h.oldest()));
  }
  const uint32_t limit = std::min(g.max_samples == 0 ? kMaxTruthSamplesPerReply : g.max_samples,
                                  kMaxTruthSamplesPerReply);
  uint64_t step = g.from_step;
  for (uint32_t k = 0; k < limit && !h.empty() && step <= h.newest(); ++k, ++step) {
    job.truth.push_back(h.at(step));
  }
  page.next_step = step;
  page.more = !h.empty() && step <= h.newest();
  rep = std::move(page);
}

void SessionService::serve(const session::WrenchRequest& req, session::Reply& rep) {
  if (!job_.wrench_ok) return setError(rep, job_.wrench_error.code, job_.wrench_error.message);
  const auto samples = static_cast<uint32_t>(job_.wrench.table.size());
  WireError e;
  if (!core_->setWrench(std::move(job_.wrench), e)) return setError(rep, e.code, e.message);
  session::WrenchReply out{req.profile, samples};
  out.profile.table.clear();  // the client has it; the reply says how many were taken
  out.profile.start_time_ns = core_->wrench().start_ns;
  rep = std::move(out);
}

// Translation only: the core checks the setting.
void SessionService::serve(const session::ProbeRequest& p, session::Reply& rep) {
  if (!p.enabled) {
    core_->removeProbe();
    rep = session::ProbeReply{};
    return;
  }
  ProbeSetting s;
  s.enabled = true;
  s.link = static_cast<int>(std::min<uint32_t>(p.link, 1000)) - 1;  // no overflow
  s.point_in_link = p.point_in_link_m;
  s.axis = p.axis;
  s.range_m = p.range_m == 0.0 ? 1.25e-3 : p.range_m;
  s.noise_m = p.noise_set ? p.noise_m : 2e-8;
  s.seed = p.seed;
  Eigen::Vector3d at;
  WireError e;
  if (!core_->setProbe(s, at, e)) return setError(rep, e.code, e.message);
  rep = session::ProbeReply{true, at};
}

void SessionService::serve(const session::StartRecordingRequest& req, session::Reply& rep) {
  const std::string& path = req.path;
  if (path.empty() || path.size() > 4096) {
    return setError(rep, ErrorCode::kInvalidArgument, "recording needs a file path");
  }
  if (telemetry_->recorder().active()) {
    return setError(rep, ErrorCode::kInvalidArgument,
                    "already recording to " + telemetry_->recorder().path());
  }
  try {
    telemetry_->startRecording(path, {req.max_size_bytes, req.rotate, req.keep_parts});
  } catch (const std::exception& e) {
    return setError(rep, ErrorCode::kInvalidArgument, e.what());
  }
  rep = recordingState();
}

void SessionService::serve(const session::FaultScheduleRequest& req, session::Reply& rep) {
  WireError e;
  if (!core_->setFaultSchedule(req.schedule, e)) return setError(rep, e.code, e.message);
  rep = session::FaultScheduleReply{static_cast<uint32_t>(core_->faultCount())};
}

// The core checks that the snapshot fits (hil/emu/server/emulator_core_snapshot.cpp).
void SessionService::serve(const session::RestoreSnapshotRequest& req, session::Reply& rep) {
  const std::string& s = req.state;
  WireError e;
  if (!core_->restore({reinterpret_cast<const uint8_t*>(s.data()), s.size()}, e)) {
    return setError(rep, e.code, e.message);
  }
  if (events_) events_->post(EventKind::kScenario, core_->state().step, "snapshot restored");
  rep = status();
}

void SessionService::serve(const session::LoadScenarioRequest& req, session::Reply& rep) {
  const std::string& path = req.emulator_config_path;
  if (path.empty() || !loader_) {
    return setError(rep, ErrorCode::kInvalidArgument,
                    "load_scenario needs an emulator config path");
  }
  try {
    loader_(path);
  } catch (const ScenarioRefused& e) {
    return setError(rep, e.code(), e.what());
  }
  rep = ScenarioInfo{path, core_->config().plant.robot.name, static_cast<uint32_t>(core_->dof())};
}

// The record is parsed into the reply by the channel, on the session thread.
void SessionService::serve(const session::TelemetrySnapshotQuery&, session::Reply& rep) {
  const auto bytes = telemetry_->latest();
  rep = session::TelemetrySnapshot{telemetry_->endpoint(), {bytes.begin(), bytes.end()}};
}

RecordingState SessionService::recordingState() const {
  const Recorder& rec = telemetry_->recorder();
  return {rec.active(), rec.path(),     rec.entries(),   rec.bytes(),
          rec.part(),   rec.partPath(), rec.stopReason()};
}

}  // namespace hil::emu
