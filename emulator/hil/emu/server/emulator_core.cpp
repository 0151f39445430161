#include "hil/emu/server/emulator_core.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "hil/util/config_error.h"
#include "hil/wire/command_check.h"

namespace hil::emu {
namespace {

// The plant names a joint as "joint N: <parameter> ..." (N from 1): the config's key.
std::string plantErrorKey(const std::string& what) {
  int joint = 0;
  char parameter[64] = "";
  if (std::sscanf(what.c_str(), "joint %d: %63s", &joint, parameter) != 2 || joint < 1) {
    return "joints";
  }
  const std::string p = parameter;
  const std::string key = p == "stiffness"            ? "stiffness_nm_per_rad"
                          : p == "end_stop_stiffness" ? "end_stop_stiffness_nm_per_rad"
                          : p == "end_stop_damping"   ? "end_stop_damping_nms_per_rad"
                          : p == "presliding_rad"     ? "presliding_rad"
                                                      : "";
  return "joints[" + std::to_string(joint - 1) + "]" + (key.empty() ? "" : "." + key);
}

}  // namespace

// The plant refuses a model it cannot integrate (std::invalid_argument, naming the joint):
// that is the config's error.
EmulatorCore::EmulatorCore(const EmulatorConfig& config) try
    : config_(config),
      as_built_(applyAsBuilt(config)),
      plant_(as_built_.plant),
      history_(config.history_samples),
      watchdog_(config.watchdog_periods, config.watchdog_reaction, config.quick_stop_s) {
  for (const auto& d : as_built_.drives) drives_.emplace_back(d);
  for (const auto& e : as_built_.encoders) encoders_.emplace_back(e);
  buildSensors();
  faults_.setLatency(config.latency);
  WireError e;
  if (!setFaultSchedule(config.faults, e)) throw ConfigError(config.file, "faults", e.message);
  reset({});
} catch (const std::invalid_argument& e) {
  throw ConfigError(config.file, plantErrorKey(e.what()), e.what());
}

// The scenario's sensors in their order; each says what its samples are.
void EmulatorCore::buildSensors() {
  std::vector<int> trackers, accels;
  std::set<std::string> names;
  for (const SensorBuilder& build : config_.sensors) {
    sensors_.push_back(build());
    const size_t first = sensor_infos_.size();
    sensors_.back()->describe(sensor_infos_);
    if (auto* p = dynamic_cast<DisplacementProbe*>(sensors_.back().get())) {
      probe_ = p;
      probe_sample_ = static_cast<int>(first);
    }
  }
  if (sensor_infos_.size() > static_cast<size_t>(kMaxSensors)) {
    throw ConfigError(config_.file, "sensors",
                      "more than " + std::to_string(kMaxSensors) + " sensor samples");
  }
  for (size_t i = 0; i < sensor_infos_.size(); ++i) {
    if (!names.insert(sensor_infos_[i].name).second) {
      throw ConfigError(config_.file, "sensors",
                        "two sensors named '" + sensor_infos_[i].name + "'");
    }
    if (sensor_infos_[i].kind == "tracker") trackers.push_back(static_cast<int>(i));
    if (sensor_infos_[i].kind == "accelerometer") accels.push_back(static_cast<int>(i));
  }
  sensor_faults_ = std::make_unique<SensorFaultStage>(trackers, accels);
}

bool EmulatorCore::setFaultSchedule(const FaultScheduleText& text, WireError& error) {
  FaultSchedule schedule;
  const FaultInjector::Targets targets{dof(), sensor_faults_->trackers(),
                                       sensor_faults_->accelerometers()};
  if (!makeFaultSchedule(text, schedule, error) || !faults_.setSchedule(schedule, targets, error)) {
    return false;
  }
  schedule_text_ = text;
  return true;
}

bool EmulatorCore::validateJointPositions(const std::vector<double>& q, WireError& error) const {
  if (q.empty()) return true;
  if (q.size() != static_cast<size_t>(dof())) {
    error = {ErrorCode::kWrongJointCount, "reset gives " + std::to_string(q.size()) +
                                              " joint positions, the robot has " +
                                              std::to_string(dof()) + " joints"};
    return false;
  }
  for (size_t i = 0; i < q.size(); ++i) {
    const auto& j = config_.plant.robot.joints[i];
    if (!std::isfinite(q[i]) || q[i] < j.lower || q[i] > j.upper) {
      error = {ErrorCode::kOutOfRange, "reset asks joint " + std::to_string(i + 1) + " (" + j.name +
                                           ") for " + std::to_string(q[i]) +
                                           " rad, outside its limits [" + std::to_string(j.lower) +
                                           ", " + std::to_string(j.upper) + "] rad"};
      return false;
    }
  }
  return true;
}

bool EmulatorCore::setPayload(double mass_kg, WireError* error) {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0 || mass_kg > kMaxPayloadKg) {
    if (error)
      *error = {ErrorCode::kOutOfRange, "payload " + std::to_string(mass_kg) +
                                            " kg asked: the mass must be finite and within [0, " +
                                            std::to_string(kMaxPayloadKg) + "] kg"};
    return false;
  }
  state_.payload_kg = mass_kg;
  return true;
}

HandshakeInfo EmulatorCore::handshake() const {
  HandshakeInfo h;
  h.robot_name = config_.plant.robot.name;
  // The drive interface reports nominal (data-sheet) figures, not the as-built ones.
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    const DriveParams& d = config_.drives[k];
    h.joints.push_back({config_.plant.robot.joints[k].name, config_.encoders[k].counts_per_rev,
                        config_.plant.joints[k].gear_ratio, d.rated_torque, d.voltage_limit,
                        static_cast<uint32_t>(d.max_torque_permille)});
  }
  h.command_interface = commandInterface();
  h.control_period_ns = config_.control_period_ns;
  h.timing_mode = config_.timing_mode;
  h.watchdog_periods = config_.watchdog_periods;
  h.fault_word = latch_.word();  // a new controller must see what it has to reset
  h.sensors = sensor_infos_;
  h.server_kind = ServerKind::kEmulator;
  h.drive_interface =
      "emulated plant (" + std::filesystem::path(config_.file).filename().string() + ")";
  return h;
}

bool EmulatorCore::validate(const DriveCommandFrame& c, WireError& error) const {
  return checkCommand(c, {dof(), commandInterface(), config_.command_range_v}, last_sequence_,
                      error);
}

void EmulatorCore::latch(const DriveCommandFrame& c) {
  last_sequence_ = c.sequence;
  received_ = c;
  received_valid_ = true;
  received_for_step_ = state_.step;
  channel_.send(c, state_.step, faults_.onCommand(c.sequence, state_.time_ns));
}

void EmulatorCore::deliverDueCommands() {
  const CommandChannel::Delivery d = channel_.deliver(state_.step);
  if (d.newest == nullptr) return;
  command_ = *d.newest;
  fresh_command_ = true;
  counters_.commands_applied += static_cast<uint64_t>(d.delivered);
  if (d.fault_reset) {
    // Clears what no longer has a cause (FaultLatch's rule).
    const FaultEffects& fx = faults_.effects();
    watchdog_.onFaultReset(latch_);
    latch_.reset(fx.drive_fault_active, fx.estop);
  }
}

void EmulatorCore::countRejected() {
  ++counters_.commands_rejected;
  if (config_.timing_mode != TimingMode::kLockstep) return;
  ++counters_.missed_periods;
  const bool was = latch_.watchdog();
  watchdog_.missed(enabled_, state_.time_ns, command_, latch_);
  if (!was && latch_.watchdog()) ++counters_.watchdog_trips;
}

void EmulatorCore::beginSession() {
  last_sequence_ = 0;
  watchdog_.restart();  // drives off; latched faults stay
  fresh_command_ = false;
  command_ = DriveCommandFrame{};
  received_valid_ = false;
  enabled_ = false;
  channel_.clear();
  success_.clear();
  feedback_.sequence = 0;
  delay_line_.restart();
  delivered_ = &feedback_;
}

const DriveFeedbackFrame& EmulatorCore::advance() {
  const FaultEffects& fx = faults_.beginPeriod(state_.time_ns, config_.control_period_ns);
  if (fx.restart) {
    // The drive interface comes back up: drives off, nothing in flight, the lease ends
    // (the channel sees takeRestart), latched faults gone as after a power cycle.
    ++counters_.restarts;
    beginSession();
    latch_.powerUp();
    restart_pending_ = true;
  }
  if (fx.payload_drop) state_.payload_kg = 0.0;
  deliverDueCommands();
  success_.push(fresh_command_);
  if (fresh_command_) {
    watchdog_.fresh();
  } else {
    if (enabled_) ++counters_.missed_periods;  // idle periods without a controller are not missed
    const bool was = latch_.watchdog();
    watchdog_.missed(enabled_, state_.time_ns, command_, latch_);
    if (!was && latch_.watchdog()) ++counters_.watchdog_trips;
  }
  fresh_command_ = false;
  driveOutputs(fx);
  // The force over this period: its value at the period's start (zero-order hold).
  input_.flange_force = wrench_.at(state_.time_ns);
  input_.force_link = wrench_.link;
  input_.force_point = wrench_.point_in_link;
  measure(plant_.step(input_, state_));
  return *delivered_;
}

void EmulatorCore::driveOutputs(const FaultEffects& fx) {
  const int n = dof();
  if (fx.estop) latch_.latchEstop();
  const bool tripped = latch_.watchdog();
  const bool quick_stop = watchdog_.quickStopping(tripped, state_.time_ns);
  const DriveCommandFrame& cmd = watchdog_.following(command_, tripped);
  if (quick_stop) {
    enabled_ = enabled_ && !latch_.estop();  // powered through the ramp if it was on
  } else {
    enabled_ = cmd.enable && !latch_.estop() && (!tripped || watchdog_.holding());
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (fx.drive_fault_onset[k]) latch_.latchDriveFault(i);
    if (fx.drive_stuck_onset[k]) stuck_setpoint_[k] = cmd.setpoint(k);
    const bool on = enabled_ && !latch_.driveFault(i);
    // An offset fault is in volts: a digital drive has no analog input to offset.
    const double offset =
        commandInterface() == CommandInterface::kAnalogVoltage ? fx.voltage_offset[k] : 0.0;
    const double v = (fx.drive_stuck[k] ? stuck_setpoint_[k] : cmd.setpoint(k)) + offset;
    DriveOutput out = drives_[k].torque(v, on);
    if (quick_stop && on) {
      // The drive's own speed loop brings the motor to rest (B phi'' = N tau_m), on top
      // of the last torque, which held the load.
      const auto& j = as_built_.plant.joints[k];
      const double t_decay = config_.quick_stop_s / 4.0;
      const double rated = drives_[k].params().rated_torque;
      const double tau =
          out.torque - j.reflectedInertia() * state_.phid[k] / (j.gear_ratio * t_decay);
      out.torque = std::fmax(-rated, std::fmin(rated, tau));
    }
    input_.motor_torque_target[k] = out.torque;
    input_.brake[k] = !on && config_.plant.joints[k].brake;
    drive_status_[k] = out.status | (tripped ? status_bit::kWatchdog : 0u) |
                       (latch_.driveFault(i) ? status_bit::kFault : 0u) |
                       (latch_.estop() ? status_bit::kEstop : 0u) |
                       (input_.brake[k] ? status_bit::kBrake : 0u);
  }
}

// Ground truth of the period, then the feedback frame: encoders, the sensors in their
// order, the fault word, the sensor faults, the sensor latency.
void EmulatorCore::measure(const FlangeTruth& f) {
  TruthSample t;
  t.step = state_.step;
  t.time_ns = state_.time_ns;
  t.q = state_.q;
  t.phi = state_.phi;
  t.flange = {f.position.x(), f.position.y(), f.position.z()};
  history_.push(t);

  feedback_.sequence = command_.sequence;
  feedback_.emulator_time_ns = state_.time_ns;
  feedback_.joint_count = dof();
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    feedback_.encoder_counts[k] = encoders_[k].counts(state_.phi[k]);
    feedback_.status[k] = drive_status_[k];
  }
  const SensorContext context{state_.time_ns, state_, plant_, f};
  size_t at = 0;
  for (const auto& s : sensors_) {
    const auto n = static_cast<size_t>(s->samples());
    s->measure(context, std::span<SensorSample>(feedback_.sensors.data() + at, n));
    at += n;
  }
  feedback_.sensor_count = static_cast<int>(at);
  feedback_.fault_word = latch_.word();
  sensor_faults_->apply(faults_.effects(), faults_, feedback_);
  delivered_ = &delay_line_.push(feedback_, faults_.effects().feedback_delay);
}

int64_t EmulatorCore::setWrench(WrenchProfile profile, WireError& error) {
  if (profile.link < -1 || profile.link >= dof()) {
    error = {ErrorCode::kOutOfRange, "wrench asks for link " + std::to_string(profile.link + 1) +
                                         ": the link must be 0 (flange) or 1-" +
                                         std::to_string(dof())};
    return -1;
  }
  profile.start_ns = std::max(profile.start_ns, state_.time_ns);
  wrench_ = std::move(profile);
  return wrench_.start_ns;
}

bool EmulatorCore::setProbe(ProbeSetting s, Eigen::Vector3d& target, WireError& error) {
  const bool ok = s.link >= 0 && s.link < dof() && s.point_in_link.allFinite() &&
                  s.point_in_link.cwiseAbs().maxCoeff() <= 3.0 && s.axis.allFinite() &&
                  s.axis.cwiseAbs().maxCoeff() <= 10.0 && s.axis.norm() >= 0.5 &&
                  std::isfinite(s.range_m) && s.range_m > 0.0 && s.range_m <= 0.1 &&
                  std::isfinite(s.noise_m) && s.noise_m >= 0.0 && s.noise_m <= 1e-3;
  if (!ok) {
    error = {ErrorCode::kOutOfRange,
             "probe needs link 1-" + std::to_string(dof()) +
                 ", a finite point within 3 m, a non-zero axis, range (0, 0.1] m and noise "
                 "[0, 1e-3] m"};
    return false;
  }
  if (probe_ == nullptr) {
    error = {ErrorCode::kInvalidArgument,
             "this scenario has no probe (add {kind: probe} to the emulator config's sensors)"};
    return false;
  }
  s.axis.normalize();
  (void)plant_.flange(state_);  // the engine at the current state
  target = plant_.pointOnLink(s.link, s.point_in_link);
  probe_->set(s, target);
  feedback_.sensors[static_cast<size_t>(probe_sample_)] = probe_->reading(state_.time_ns);
  return true;
}

void EmulatorCore::removeProbe() {
  if (probe_ != nullptr) probe_->remove();
}

std::vector<double> EmulatorCore::reset(const std::vector<double>& q) {
  JointArray target = config_.home;
  if (!q.empty()) {
    for (size_t i = 0; i < q.size() && i < static_cast<size_t>(kMaxJoints); ++i) target[i] = q[i];
  }
  const double payload = state_.payload_kg;
  state_ = plant_.equilibrium(target, payload);
  wrench_ = WrenchProfile{};  // a reset starts undisturbed; the payload stays attached
  for (const auto& s : sensors_) s->reset();
  history_.clear();
  beginSession();
  faults_.arm();
  latch_.powerUp();  // the testbed starts again
  restart_pending_ = false;
  sensor_faults_->reset();
  for (int i = 0; i < dof(); ++i) {
    drive_status_[static_cast<size_t>(i)] =
        config_.plant.joints[static_cast<size_t>(i)].brake ? status_bit::kBrake : 0u;
  }
  measure(plant_.flange(state_));
  return {target.begin(), target.begin() + dof()};
}

}  // namespace hil::emu
