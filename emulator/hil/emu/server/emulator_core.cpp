#include "hil/emu/server/emulator_core.h"

#include <cmath>
#include <string>

#include "hil/emu/config/as_built.h"
#include "hil/util/config_error.h"
#include "hil/wire/command_check.h"

namespace hil::emu {
EmulatorCore::EmulatorCore(const EmulatorConfig& config)
    : config_(config),
      as_built_(applyAsBuilt(config)),
      plant_(as_built_.plant),
      tracker_(config.tracker),
      history_(config.history_samples) {
  for (const auto& d : as_built_.drives) drives_.emplace_back(d);
  for (const auto& e : as_built_.encoders) encoders_.emplace_back(e);
  faults_.setLatency(config.latency);
  WireError e;
  if (!setFaultSchedule(config.faults, e)) throw ConfigError(config.file, "faults", e.message);
  reset({});
}

bool EmulatorCore::setFaultSchedule(const FaultScheduleText& text, WireError& error) {
  FaultSchedule schedule;
  if (!makeFaultSchedule(text, schedule, error) ||
      !faults_.setSchedule(schedule, dof(), 1 + tracker_.params().worktable_count, error)) {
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
      error = {ErrorCode::kOutOfRange, "joint position " + std::to_string(i + 1) +
                                           " is not finite or outside the limits of " + j.name};
      return false;
    }
  }
  return true;
}

HandshakeInfo EmulatorCore::handshake() const {
  HandshakeInfo h;
  h.robot_name = config_.plant.robot.name;
  // The drive interface reports nominal (data-sheet) figures, not the as-built ones.
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    h.joints.push_back({config_.plant.robot.joints[k].name, config_.encoders[k].counts_per_rev,
                        config_.plant.joints[k].gear_ratio, config_.drives[k].rated_torque,
                        config_.drives[k].voltage_limit});
  }
  h.control_period_ns = config_.control_period_ns;
  h.timing_mode = config_.timing_mode;
  h.watchdog_periods = config_.watchdog_periods;
  h.fault_word = latch_.word();  // a new controller must see what it has to reset
  return h;
}

bool EmulatorCore::validate(const DriveCommandFrame& c, WireError& error) const {
  return checkCommand(c, dof(), config_.command_range_v, last_sequence_, error);
}

void EmulatorCore::latch(const DriveCommandFrame& c) {
  last_sequence_ = c.sequence;
  received_ = c;
  received_valid_ = true;
  received_for_step_ = state_.step;
  const CommandFate fate = faults_.onCommand(c.sequence, state_.time_ns);
  if (fate.lost) {
    ++counters_.commands_lost;
    return;
  }
  const uint64_t due =
      2 * (state_.step + static_cast<uint64_t>(fate.delay_periods)) + (fate.held_back ? 1u : 0u);
  for (int copies = fate.duplicated ? 2 : 1; copies > 0; --copies) {
    InFlight* slot = nullptr;
    for (auto& f : in_flight_) {
      if (!f.used) {
        slot = &f;
        break;
      }
    }
    if (slot == nullptr) {  // more in flight than the channel holds: this one is lost
      ++counters_.commands_lost;
      return;
    }
    *slot = {true, due, arrivals_++, c};
  }
}

// The commands due in this period reach the drives in order; one older than the newest
// the drives have (reordered, duplicated) is ignored, as a drive ignores a repeated
// sequence number.
void EmulatorCore::deliverDueCommands() {
  const uint64_t now = 2 * state_.step + 1;
  for (;;) {
    InFlight* next = nullptr;
    for (auto& f : in_flight_) {
      if (f.used && f.due <= now &&
          (next == nullptr || f.due < next->due || (f.due == next->due && f.order < next->order))) {
        next = &f;
      }
    }
    if (next == nullptr) return;
    next->used = false;
    if (next->command.sequence <= last_delivered_sequence_) {
      ++counters_.stale_deliveries;
      continue;
    }
    last_delivered_sequence_ = next->command.sequence;
    command_ = next->command;
    fresh_command_ = true;
    ++counters_.commands_applied;
    if (command_.fault_reset) applyFaultReset();
  }
}

void EmulatorCore::applyFaultReset() {
  const FaultEffects& fx = faults_.effects();
  if (latch_.watchdog()) missed_periods_ = 0;
  latch_.reset(fx.drive_fault_active, fx.estop);
  holding_ = false;
}

void EmulatorCore::clearChannel() {
  for (auto& f : in_flight_) f.used = false;
  last_delivered_sequence_ = 0;
}

void EmulatorCore::countRejected() {
  ++counters_.commands_rejected;
  if (config_.timing_mode == TimingMode::kLockstep) {
    ++missed_periods_;
    ++counters_.missed_periods;
    tripWatchdogIfDue();
  }
}

void EmulatorCore::tripWatchdogIfDue() {
  if (enabled_ && !latch_.watchdog() && missed_periods_ >= config_.watchdog_periods) {
    latch_.tripWatchdog();
    watchdog_trip_ns_ = state_.time_ns;
    watchdog_trip_pending_ = true;
    // hold_last keeps the output the drives had, not whatever arrives later.
    held_command_ = command_;
    holding_ = config_.watchdog_reaction == WatchdogReaction::kHoldLast;
    ++counters_.watchdog_trips;
  }
}

void EmulatorCore::beginSession() {
  last_sequence_ = 0;
  missed_periods_ = 0;
  holding_ = false;  // drives off; latched faults stay
  fresh_command_ = false;
  command_ = DriveCommandFrame{};
  received_valid_ = false;
  enabled_ = false;
  clearChannel();
  success_.clear();
  feedback_.sequence = 0;
  // Sensor latency builds up again from here: no frame of an earlier session is sent.
  measured_count_ = 0;
  delivered_index_ = 0;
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
    missed_periods_ = 0;
  } else {
    ++missed_periods_;
    if (enabled_) ++counters_.missed_periods;  // idle periods without a controller are not missed
    tripWatchdogIfDue();
  }
  fresh_command_ = false;
  driveOutputs(fx);
  // The force over this period: its value at the period's start (zero-order hold).
  input_.flange_force = wrench_.at(state_.time_ns);
  input_.force_link = wrench_.link;
  input_.force_point = wrench_.point_in_link;
  recordTruthAndFeedback(plant_.step(input_, state_));
  return *delivered_;
}

void EmulatorCore::driveOutputs(const FaultEffects& fx) {
  const int n = dof();
  if (fx.estop) latch_.latchEstop();
  const bool tripped = latch_.watchdog();
  const bool quick_stop =
      tripped && config_.watchdog_reaction == WatchdogReaction::kQuickStop &&
      state_.time_ns - watchdog_trip_ns_ < static_cast<int64_t>(config_.quick_stop_s * 1e9);
  // After a trip the drives follow nothing new until a fault reset.
  const DriveCommandFrame& cmd = tripped ? held_command_ : command_;
  if (quick_stop) {
    enabled_ = enabled_ && !latch_.estop();  // powered through the ramp if it was on
  } else {
    enabled_ = cmd.enable && !latch_.estop() && (!tripped || holding_);
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (fx.drive_fault_onset[k]) latch_.latchDriveFault(i);
    if (fx.drive_stuck_onset[k]) stuck_voltage_[k] = cmd.voltage[k];
    const bool on = enabled_ && !latch_.driveFault(i);
    const double v =
        (fx.drive_stuck[k] ? stuck_voltage_[k] : cmd.voltage[k]) + fx.voltage_offset[k];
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

void EmulatorCore::recordTruthAndFeedback(const FlangeTruth& f) {
  const int n = dof();
  TruthSample t;
  t.step = state_.step;
  t.time_ns = state_.time_ns;
  t.q = state_.q;
  t.phi = state_.phi;
  t.flange = {f.position.x(), f.position.y(), f.position.z()};
  history_.push(t);

  tracker_.update(state_.time_ns, f.position, f.orientation);
  feedback_.sequence = command_.sequence;
  feedback_.emulator_time_ns = state_.time_ns;
  feedback_.joint_count = n;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    feedback_.encoder_counts[k] = encoders_[k].counts(state_.phi[k]);
    feedback_.status[k] = drive_status_[k];
  }
  feedback_.tracker = tracker_.latest();
  if (probe_.setting().enabled) {
    probe_.update(plant_.pointOnLink(probe_.setting().link, probe_.setting().point_in_link));
  }
  feedback_.probe = probe_.reading();
  feedback_.worktable_count = tracker_.params().worktable_count;
  for (int i = 0; i < feedback_.worktable_count; ++i) {
    feedback_.worktable[static_cast<size_t>(i)] = tracker_.latestWorktable(i);
  }
  feedback_.fault_word = faultWord();
  applySensorFaults(faults_.effects(), feedback_);

  // Sensor latency: the frame of `delay` periods ago, never older than the one sent
  // before (a late frame does not overtake an earlier one).
  measured_[measured_count_ % kFeedbackDepth] = feedback_;
  ++measured_count_;
  const uint64_t newest = measured_count_ - 1;
  const uint64_t delay = std::min<uint64_t>(static_cast<uint64_t>(faults_.effects().feedback_delay),
                                            std::min<uint64_t>(newest, kFeedbackDepth - 1));
  delivered_index_ = std::max(delivered_index_, newest - delay);
  delivered_ = delay == 0 && delivered_index_ == newest
                   ? &feedback_
                   : &measured_[delivered_index_ % kFeedbackDepth];
}

void EmulatorCore::applySensorFaults(const FaultEffects& fx, DriveFeedbackFrame& fb) {
  for (int i = 0; i < fb.joint_count; ++i) {
    const auto k = static_cast<size_t>(i);
    const int64_t truth = fb.encoder_counts[k];
    const int64_t step = truth - last_true_count_[k];
    last_true_count_[k] = truth;
    count_offset_[k] += fx.encoder_jump[k];
    if (fx.encoder_stuck[k]) {
      count_offset_[k] -= step;  // the reported count stays where it was
    } else if (fx.encoder_missed_fraction[k] > 0.0) {
      // A share of the increments never reaches the counter (a dirty disk, a noisy line).
      missed_fraction_acc_[k] += fx.encoder_missed_fraction[k] * static_cast<double>(step);
      const double whole = std::trunc(missed_fraction_acc_[k]);
      count_offset_[k] -= static_cast<int64_t>(whole);
      missed_fraction_acc_[k] -= whole;
    }
    fb.encoder_counts[k] = truth + count_offset_[k];
  }
  for (int t = 0; t < 1 + fb.worktable_count; ++t) {
    const auto u = static_cast<size_t>(t);
    TrackerFrame& s = t == 0 ? fb.tracker : fb.worktable[u - 1];
    if (fx.tracker_stale[u]) {
      if (!stale_held_[u]) stale_frame_[u] = s;
      stale_held_[u] = true;
      s = stale_frame_[u];
      continue;
    }
    stale_held_[u] = false;
    if (fx.tracker_occluded[u]) s.valid = false;
    if (!s.valid) continue;
    if (fx.tracker_noise_m > 0.0) {
      if (noise_sample_time_[u] != s.sample_time_ns) {  // one draw per sample, not per period
        noise_sample_time_[u] = s.sample_time_ns;
        for (auto& o : noise_offset_[u]) o = fx.tracker_noise_m * faults_.normal();
      }
      for (size_t a = 0; a < 3; ++a) s.position_m[a] += noise_offset_[u][a];
    }
    for (size_t a = 0; a < 3; ++a) s.position_m[a] += fx.tracker_offset_m[a];
  }
}

Eigen::Vector3d EmulatorCore::setProbe(const ProbeSetting& s) {
  (void)plant_.flange(state_);  // the engine at the current state
  const Eigen::Vector3d target = plant_.pointOnLink(s.link, s.point_in_link);
  probe_.set(s, target);
  feedback_.probe = probe_.reading();
  return target;
}

std::vector<double> EmulatorCore::reset(const std::vector<double>& q) {
  JointArray target = config_.home;
  if (!q.empty()) {
    for (size_t i = 0; i < q.size() && i < static_cast<size_t>(kMaxJoints); ++i) target[i] = q[i];
  }
  const double payload = state_.payload_kg;
  state_ = plant_.equilibrium(target, payload);
  wrench_ = WrenchProfile{};  // a reset starts undisturbed; the payload stays attached
  probe_.remove();
  tracker_.reset();
  history_.clear();
  beginSession();
  faults_.arm();
  latch_.powerUp();  // the testbed starts again
  restart_pending_ = false;
  watchdog_trip_pending_ = false;
  count_offset_.fill(0);
  missed_fraction_acc_.fill(0.0);
  stale_held_.fill(false);
  noise_sample_time_.fill(-1);
  for (int i = 0; i < dof(); ++i) {
    drive_status_[static_cast<size_t>(i)] =
        config_.plant.joints[static_cast<size_t>(i)].brake ? status_bit::kBrake : 0u;
  }
  recordTruthAndFeedback(plant_.flange(state_));
  return {target.begin(), target.begin() + dof()};
}

}  // namespace hil::emu
