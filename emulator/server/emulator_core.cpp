#include "server/emulator_core.h"

#include <cmath>
#include <string>

#include "config/as_built.h"

namespace hil::emu {
EmulatorCore::EmulatorCore(const EmulatorConfig& config)
    : config_(config),
      as_built_(applyAsBuilt(config)),
      plant_(as_built_.plant),
      tracker_(config.tracker),
      history_(config.history_samples) {
  for (const auto& d : as_built_.drives) drives_.emplace_back(d);
  for (const auto& e : as_built_.encoders) encoders_.emplace_back(e);
  reset({});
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
  return h;
}

bool EmulatorCore::validate(const DriveCommandFrame& c, WireError& error) const {
  if (c.joint_count != dof()) {
    error = {ErrorCode::kWrongJointCount, "command has " + std::to_string(c.joint_count) +
                                              " voltages, the robot has " + std::to_string(dof()) +
                                              " joints"};
    return false;
  }
  for (int i = 0; i < c.joint_count; ++i) {
    const double v = c.voltage[static_cast<size_t>(i)];
    if (!std::isfinite(v)) {
      error = {ErrorCode::kNotFinite,
               "voltage of joint " + std::to_string(i + 1) + " is not finite"};
      return false;
    }
    if (std::abs(v) > config_.command_range_v) {
      error = {ErrorCode::kOutOfRange, "voltage of joint " + std::to_string(i + 1) + " is " +
                                           std::to_string(v) + " V, outside +-" +
                                           std::to_string(config_.command_range_v) + " V"};
      return false;
    }
  }
  if (c.sequence <= last_sequence_) {
    error = {ErrorCode::kStaleSequence, "sequence " + std::to_string(c.sequence) +
                                            " is not newer than " + std::to_string(last_sequence_)};
    return false;
  }
  return true;
}

void EmulatorCore::latch(const DriveCommandFrame& c) {
  command_ = c;
  last_sequence_ = c.sequence;
  fresh_command_ = true;
  ++counters_.commands_applied;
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
  if (enabled_ && !watchdog_tripped_ && missed_periods_ >= config_.watchdog_periods) {
    watchdog_tripped_ = true;
    ++counters_.watchdog_trips;
  }
}

void EmulatorCore::beginSession() {
  last_sequence_ = 0;
  watchdog_tripped_ = false;
  missed_periods_ = 0;
  fresh_command_ = false;
  command_ = DriveCommandFrame{};
  enabled_ = false;
  feedback_.sequence = 0;
}

const DriveFeedbackFrame& EmulatorCore::advance() {
  if (fresh_command_) {
    missed_periods_ = 0;
  } else {
    ++missed_periods_;
    if (enabled_) ++counters_.missed_periods;  // idle periods without a controller are not missed
    tripWatchdogIfDue();
  }
  fresh_command_ = false;
  enabled_ = command_.enable && !watchdog_tripped_;
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    const DriveOutput out = drives_[k].torque(command_.voltage[k], enabled_);
    input_.motor_torque_target[k] = out.torque;
    input_.brake[k] = !enabled_ && config_.plant.joints[k].brake;
    drive_status_[k] = out.status | (watchdog_tripped_ ? status_bit::kWatchdog : 0u) |
                       (input_.brake[k] ? status_bit::kBrake : 0u);
  }
  // The force over this period: its value at the period's start (zero-order hold).
  input_.flange_force = wrench_.at(state_.time_ns);
  input_.force_link = wrench_.link;
  input_.force_point = wrench_.point_in_link;
  recordTruthAndFeedback(plant_.step(input_, state_));
  feedback_.sequence = command_.sequence;
  return feedback_;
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
  for (int i = 0; i < dof(); ++i) {
    drive_status_[static_cast<size_t>(i)] =
        config_.plant.joints[static_cast<size_t>(i)].brake ? status_bit::kBrake : 0u;
  }
  recordTruthAndFeedback(plant_.flange(state_));
  return {target.begin(), target.begin() + dof()};
}

}  // namespace hil::emu
