#include "server/session_channel.h"

#include <algorithm>

#include "hil/net/router_peer.h"
#include "hil/net/socket_factory.h"
#include "hil/v1/session.pb.h"
#include "hil/wire/fault_convert.h"

namespace hil::emu {
namespace {

constexpr uint32_t kMaxSamplesPerReply = 20000;

void setError(v1::SessionReply& r, ErrorCode code, const std::string& message) {
  r.mutable_error()->set_code(static_cast<v1::ErrorCode>(code));
  r.mutable_error()->set_message(message);
}

void fill(v1::GroundTruthSample& out, const TruthSample& t, int dof) {
  out.set_step(t.step);
  out.set_time_ns(t.time_ns);
  for (int i = 0; i < dof; ++i) {
    out.add_link_position_rad(t.q[static_cast<size_t>(i)]);
    out.add_motor_position_rad(t.phi[static_cast<size_t>(i)]);
  }
  out.mutable_flange_position_m()->set_x(t.flange[0]);
  out.mutable_flange_position_m()->set_y(t.flange[1]);
  out.mutable_flange_position_m()->set_z(t.flange[2]);
}

bool finitePoint(const v1::Vector3& v, double limit) {
  for (double c : {v.x(), v.y(), v.z()}) {
    if (!std::isfinite(c) || std::abs(c) > limit) return false;
  }
  return true;
}

// Checks a wrench request before it can reach the physics.
bool toWrench(const v1::WrenchProfile& p, int64_t now_ns, int dof, WrenchProfile& w, WireError& e) {
  switch (p.shape()) {
    case v1::WrenchProfile::SHAPE_NONE:
      w.shape = WrenchProfile::Shape::kNone;
      break;
    case v1::WrenchProfile::SHAPE_CONSTANT:
      w.shape = WrenchProfile::Shape::kConstant;
      break;
    case v1::WrenchProfile::SHAPE_SINUSOID:
      w.shape = WrenchProfile::Shape::kSinusoid;
      break;
    case v1::WrenchProfile::SHAPE_SQUARE:
      w.shape = WrenchProfile::Shape::kSquare;
      break;
    case v1::WrenchProfile::SHAPE_STEPS:
      w.shape = WrenchProfile::Shape::kSteps;
      if (p.step_count() < 1 || p.step_count() > 1000 || !std::isfinite(p.step_duration_s()) ||
          p.step_duration_s() <= 0.0 || p.step_duration_s() > 3600.0) {
        e = {ErrorCode::kOutOfRange, "a steps wrench needs 1-1000 steps of (0, 3600] s"};
        return false;
      }
      w.steps = static_cast<int>(p.step_count());
      w.step_ns = std::llround(p.step_duration_s() * 1e9);
      break;
    case v1::WrenchProfile::SHAPE_TABLE: {
      w.shape = WrenchProfile::Shape::kTable;
      if (p.table_size() < 1 || p.table_size() > 100'000) {
        e = {ErrorCode::kOutOfRange, "a table wrench needs 1 to 100000 samples"};
        return false;
      }
      w.table.reserve(static_cast<size_t>(p.table_size()));
      for (const auto& s : p.table()) {
        const int64_t t = std::isfinite(s.t_s()) && s.t_s() >= 0.0 && s.t_s() < 1e6
                              ? std::llround(s.t_s() * 1e9)
                              : -1;
        if (t < 0 || (!w.table.empty() && t <= w.table.back().t_ns) ||
            !finitePoint(s.force_n(), 1000.0)) {
          e = {ErrorCode::kOutOfRange,
               "table wrench sample " + std::to_string(w.table.size() + 1) +
                   ": times must be finite, >= 0 and increasing, forces finite within +-1000 N"};
          return false;
        }
        w.table.push_back({t, {s.force_n().x(), s.force_n().y(), s.force_n().z()}});
      }
      break;
    }
    default:
      e = {ErrorCode::kInvalidArgument,
           "wrench shape must be none, constant, sinusoid, square, steps or table"};
      return false;
  }
  if (p.link() > static_cast<uint32_t>(dof)) {
    e = {ErrorCode::kOutOfRange, "wrench link must be 0 (flange) or 1-" + std::to_string(dof)};
    return false;
  }
  if (!finitePoint(p.point_in_link_m(), 3.0)) {
    e = {ErrorCode::kOutOfRange, "wrench point_in_link_m must be finite and within 3 m"};
    return false;
  }
  w.link = static_cast<int>(p.link()) - 1;
  w.point_in_link = {p.point_in_link_m().x(), p.point_in_link_m().y(), p.point_in_link_m().z()};
  w.force_n = {p.force_n().x(), p.force_n().y(), p.force_n().z()};
  for (double f : w.force_n) {
    if (!std::isfinite(f) || std::abs(f) > 1000.0) {
      e = {ErrorCode::kOutOfRange, "wrench force components must be finite and within +-1000 N"};
      return false;
    }
  }
  const bool periodic =
      w.shape == WrenchProfile::Shape::kSinusoid || w.shape == WrenchProfile::Shape::kSquare;
  if (!std::isfinite(p.frequency_hz()) || p.frequency_hz() < 0.0 || p.frequency_hz() > 1000.0 ||
      (periodic && p.frequency_hz() == 0.0)) {
    e = {ErrorCode::kOutOfRange,
         "wrench frequency must be within (0, 1000] Hz for a periodic shape"};
    return false;
  }
  if (!std::isfinite(p.duration_s()) || p.duration_s() < 0.0 || p.duration_s() > 1e6) {
    e = {ErrorCode::kOutOfRange, "wrench duration must be finite and >= 0 s"};
    return false;
  }
  w.frequency_hz = p.frequency_hz();
  w.start_ns = std::max(p.start_time_ns(), now_ns);
  w.duration_ns = std::llround(p.duration_s() * 1e9);
  return true;
}

}  // namespace

SessionChannel::SessionChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
                               const DriveChannel& drive, const DaemonStats& stats,
                               Telemetry& telemetry, const net::Security& security)
    : core_(&core),
      drive_(&drive),
      stats_(stats),
      telemetry_(&telemetry),
      socket_(net::makeSocket(ctx, zmq::socket_type::router, net::sessionLimits(), security)) {
  net::bindOrThrow(socket_, endpoint, "session");
}

void SessionChannel::drain() {
  net::PeerMessage m;
  while (net::receiveFromPeer(socket_, m, zmq::recv_flags::dontwait)) {
    const std::string out = handle(m.body);
    // A client that went away before its reply has nothing to deliver it to.
    (void)net::replyToPeer(socket_, m.id, m.req_envelope, out.data(), out.size());
  }
}

std::string SessionChannel::handle(const zmq::message_t& body) {
  v1::SessionRequest req;
  v1::SessionReply rep;
  if (!req.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    ++malformed_;
    ++errors_[static_cast<size_t>(ErrorCode::kMalformed)];
    setError(rep, ErrorCode::kMalformed, "session message is not a hil.v1.SessionRequest");
    return rep.SerializeAsString();
  }
  rep.set_request_id(req.request_id());
  serve(req, rep);
  if (rep.has_error()) {
    const auto code = static_cast<size_t>(rep.error().code());
    ++errors_[code < kErrorCodeCount ? code : 0];
  }
  // What changes the emulator goes into a running recording, with its outcome.
  switch (req.request_case()) {
    case v1::SessionRequest::kReset:
    case v1::SessionRequest::kSetPayload:
    case v1::SessionRequest::kSetWrench:
    case v1::SessionRequest::kSetProbe:
    case v1::SessionRequest::kSetFaultSchedule:
      telemetry_->onSession({static_cast<const uint8_t*>(body.data()), body.size()},
                            !rep.has_error(), rep.has_error() ? rep.error().message() : "");
      break;
    default:
      break;
  }
  return rep.SerializeAsString();
}

void SessionChannel::serve(const v1::SessionRequest& req, v1::SessionReply& rep) {
  const int dof = core_->dof();
  switch (req.request_case()) {
    case v1::SessionRequest::kStatus: {
      auto* s = rep.mutable_status();
      const auto& cfg = core_->config();
      s->set_protocol_version(kProtocolVersion);
      s->set_robot_name(cfg.plant.robot.name);
      s->set_joint_count(static_cast<uint32_t>(dof));
      s->set_timing_mode(cfg.timing_mode == TimingMode::kRealtime ? v1::TIMING_MODE_REALTIME
                                                                  : v1::TIMING_MODE_LOCKSTEP);
      s->set_control_period_ns(cfg.control_period_ns);
      s->set_drive_endpoint(drive_->endpoint());
      s->set_step(core_->state().step);
      s->set_emulator_time_ns(core_->state().time_ns);
      s->set_controller_connected(drive_->connected());
      s->set_controller_name(drive_->controllerName());
      s->set_drives_enabled(core_->drivesEnabled());
      s->set_payload_kg(core_->payload());
      s->set_commands_applied(core_->counters().commands_applied);
      s->set_commands_rejected(core_->counters().commands_rejected);
      s->set_watchdog_trips(core_->counters().watchdog_trips);
      s->set_late_periods(stats_.late_periods);
      s->set_malformed_messages(malformed_ + drive_->malformed());
      s->set_dropped_feedback(drive_->droppedReplies());
      s->set_telemetry_endpoint(telemetry_->endpoint());
      s->set_recording(telemetry_->recorder().active());
      s->set_recording_path(telemetry_->recorder().path());
      s->set_emulator_config_path(telemetry_->configPath());
      s->set_missed_periods(core_->counters().missed_periods);
      s->set_commands_lost(core_->counters().commands_lost);
      s->set_stale_deliveries(core_->counters().stale_deliveries);
      s->set_command_success_rate(core_->commandSuccessRate());
      s->set_fault_word(core_->faultWord());
      s->set_faults_scheduled(static_cast<uint32_t>(core_->faultCount()));
      s->set_restarts(core_->counters().restarts);
      for (size_t code = 0; code < kErrorCodeCount; ++code) {
        const uint64_t count = errors_[code] + drive_->errorsSent()[code];
        if (count == 0) continue;
        auto* e = s->add_errors();
        e->set_code(static_cast<v1::ErrorCode>(code));
        e->set_count(count);
      }
      s->set_auth_refused(stats_.auth_refused.load(std::memory_order_relaxed));
      break;
    }
    case v1::SessionRequest::kReset: {
      std::vector<double> q(req.reset().joint_position_rad().begin(),
                            req.reset().joint_position_rad().end());
      WireError e;
      if (!core_->validateJointPositions(q, e)) {
        setError(rep, e.code, e.message);
        break;
      }
      for (double v : core_->reset(q)) rep.mutable_reset()->add_joint_position_rad(v);
      break;
    }
    case v1::SessionRequest::kSetPayload: {
      const double m = req.set_payload().mass_kg();
      if (!std::isfinite(m) || m < 0.0 || m > 50.0) {
        setError(rep, ErrorCode::kOutOfRange, "payload mass must be finite and within [0, 50] kg");
        break;
      }
      core_->setPayload(m);
      rep.mutable_payload()->set_mass_kg(m);
      break;
    }
    case v1::SessionRequest::kGroundTruth: {
      const auto& g = req.ground_truth();
      const TruthHistory& h = core_->history();
      auto* out = rep.mutable_ground_truth();
      out->set_oldest_available(h.oldest());
      for (int i = 0; i < dof; ++i) {
        out->add_joint_stiffness_nm_per_rad(
            core_->plantModel().joints[static_cast<size_t>(i)].stiffness);
      }
      if (!g.history()) {
        fill(*out->add_samples(), h.at(h.newest()), dof);
        out->set_next_step(h.newest() + 1);
        break;
      }
      if (!h.empty() && g.from_step() < h.oldest()) {
        setError(rep, ErrorCode::kHistoryLost,
                 "ground truth from step " + std::to_string(g.from_step()) +
                     " was overwritten; the oldest stored step is " + std::to_string(h.oldest()));
        break;
      }
      const uint32_t limit = std::min(g.max_samples() == 0 ? kMaxSamplesPerReply : g.max_samples(),
                                      kMaxSamplesPerReply);
      uint64_t step = g.from_step();
      for (uint32_t k = 0; k < limit && !h.empty() && step <= h.newest(); ++k, ++step) {
        fill(*out->add_samples(), h.at(step), dof);
      }
      out->set_next_step(step);
      break;
    }
    case v1::SessionRequest::kSetWrench: {
      const auto& p = req.set_wrench().profile();
      WireError e;
      WrenchProfile w;
      if (!toWrench(p, core_->state().time_ns, dof, w, e)) {
        setError(rep, e.code, e.message);
        break;
      }
      core_->setWrench(w);
      auto* out = rep.mutable_wrench()->mutable_profile();
      *out = p;
      out->clear_table();  // the client has it; the reply says how many were taken
      out->set_start_time_ns(w.start_ns);
      rep.mutable_wrench()->set_table_samples(static_cast<uint32_t>(w.table.size()));
      break;
    }
    case v1::SessionRequest::kSetProbe: {
      const auto& p = req.set_probe();
      if (!p.enabled()) {
        core_->removeProbe();
        rep.mutable_probe()->set_enabled(false);
        break;
      }
      const Eigen::Vector3d axis(p.axis().x(), p.axis().y(), p.axis().z());
      const double range = p.range_m() == 0.0 ? 1.25e-3 : p.range_m();
      const double noise = p.noise_set() ? p.noise_m() : 2e-8;
      if (p.link() < 1 || p.link() > static_cast<uint32_t>(dof) ||
          !finitePoint(p.point_in_link_m(), 3.0) || !finitePoint(p.axis(), 10.0) ||
          axis.norm() < 0.5 || !std::isfinite(range) || range <= 0.0 || range > 0.1 ||
          !std::isfinite(noise) || noise < 0.0 || noise > 1e-3) {
        setError(rep, ErrorCode::kOutOfRange,
                 "probe needs link 1-" + std::to_string(dof) +
                     ", a finite point within 3 m, a non-zero axis, range (0, 0.1] m and noise "
                     "[0, 1e-3] m");
        break;
      }
      ProbeSetting s;
      s.enabled = true;
      s.link = static_cast<int>(p.link()) - 1;
      s.point_in_link = {p.point_in_link_m().x(), p.point_in_link_m().y(), p.point_in_link_m().z()};
      s.axis = axis.normalized();
      s.range_m = range;
      s.noise_m = noise;
      s.seed = p.seed();
      const Eigen::Vector3d at = core_->setProbe(s);
      auto* out = rep.mutable_probe();
      out->set_enabled(true);
      out->mutable_target_m()->set_x(at.x());
      out->mutable_target_m()->set_y(at.y());
      out->mutable_target_m()->set_z(at.z());
      break;
    }
    case v1::SessionRequest::kStartRecording: {
      const std::string& path = req.start_recording().path();
      if (path.empty() || path.size() > 4096) {
        setError(rep, ErrorCode::kInvalidArgument, "recording needs a file path");
        break;
      }
      if (telemetry_->recorder().active()) {
        setError(rep, ErrorCode::kInvalidArgument,
                 "already recording to " + telemetry_->recorder().path());
        break;
      }
      try {
        telemetry_->startRecording(path);
      } catch (const std::exception& e) {
        setError(rep, ErrorCode::kInvalidArgument, e.what());
        break;
      }
      fillRecording(*rep.mutable_recording());
      break;
    }
    case v1::SessionRequest::kStopRecording:
      telemetry_->stopRecording();
      fillRecording(*rep.mutable_recording());
      break;
    case v1::SessionRequest::kSetFaultSchedule: {
      WireError e;
      if (!core_->setFaultSchedule(fromProto(req.set_fault_schedule()), e)) {
        setError(rep, e.code, e.message);
        break;
      }
      rep.mutable_fault_schedule()->set_scheduled(static_cast<uint32_t>(core_->faultCount()));
      break;
    }
    case v1::SessionRequest::kLoadScenario: {
      const std::string& path = req.load_scenario().emulator_config_path();
      if (path.empty() || !loader_) {
        setError(rep, ErrorCode::kInvalidArgument, "load_scenario needs an emulator config path");
        break;
      }
      try {
        loader_(path);
      } catch (const ScenarioRefused& e) {
        setError(rep, e.code(), e.what());
        break;
      }
      auto* out = rep.mutable_scenario();
      out->set_emulator_config_path(path);
      out->set_robot_name(core_->config().plant.robot.name);
      out->set_joint_count(static_cast<uint32_t>(core_->dof()));
      break;
    }
    case v1::SessionRequest::kTelemetrySnapshot: {
      auto* out = rep.mutable_telemetry_snapshot();
      out->set_telemetry_endpoint(telemetry_->endpoint());
      const auto bytes = telemetry_->latest();
      if (!bytes.empty() &&
          !out->mutable_latest()->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
        setError(rep, ErrorCode::kInternal, "the latest period record does not parse");
      }
      break;
    }
    case v1::SessionRequest::REQUEST_NOT_SET:
      ++malformed_;
      setError(rep, ErrorCode::kUnknownMessage, "session request carries no known request");
      break;
  }
}

void SessionChannel::fillRecording(v1::RecordingReply& r) const {
  const Recorder& rec = telemetry_->recorder();
  r.set_recording(rec.active());
  r.set_path(rec.path());
  r.set_entries(rec.entries());
  r.set_bytes(rec.bytes());
}

}  // namespace hil::emu
