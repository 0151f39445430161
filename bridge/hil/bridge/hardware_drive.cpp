#include "hil/bridge/hardware_drive.h"

#include <cmath>

#include "hil/wire/command_check.h"

namespace hil::bridge {

HardwareDrive::HardwareDrive(const BridgeConfig& config, IoBackend& io)
    : config_(config),
      io_(io),
      watchdog_(config.watchdog_periods, drive::WatchdogReaction::kTorqueOff, 0.0) {
  safeState();
  // The first feedback (a controller's first read) carries the encoders as they are.
  if (!io_.readInputs(inputs_)) ++counters_.io_errors;
  measure(inputs_);
}

HardwareDrive::~HardwareDrive() {
  safeState();
}

HandshakeInfo HardwareDrive::handshake() const {
  HandshakeInfo h;
  h.robot_name = config_.robot_name;
  for (const BridgeJoint& j : config_.joints) {
    h.joints.push_back(
        {j.name, j.counts_per_rev, j.gear_ratio, j.rated_torque_nm, j.voltage_limit_v, 0});
  }
  h.command_interface = CommandInterface::kAnalogVoltage;
  h.control_period_ns = config_.control_period_ns;
  h.timing_mode = config_.timing_mode;
  h.watchdog_periods = config_.watchdog_periods;
  h.fault_word = latch_.word();  // a new controller must see what it has to reset
  h.server_kind = ServerKind::kBridge;
  h.drive_interface = io_.describe();
  return h;  // no sensors besides the encoders: trackers and probes are other devices
}

bool HardwareDrive::validate(const DriveCommandFrame& c, WireError& error) const {
  // The accepted range is the drives' own: a command beyond it is clamped, not refused
  // (checkCommand's 12 V covers every amplifier's ±10 V input).
  return checkCommand(c,
                      {static_cast<int>(config_.joints.size()), CommandInterface::kAnalogVoltage},
                      last_sequence_, error);
}

void HardwareDrive::accept(const DriveCommandFrame& c) {
  last_sequence_ = c.sequence;
  command_ = c;
  fresh_ = true;
}

void HardwareDrive::countRejected() {
  ++counters_.commands_rejected;
  if (config_.timing_mode != TimingMode::kLockstep) return;
  missPeriod();
  if (latch_.watchdog() && outputs_live_) {
    enabled_ = false;
    safeState();  // no period will pass until the next command: off now
  }
}

void HardwareDrive::beginSession() {
  last_sequence_ = 0;
  watchdog_.restart();  // latched faults stay
  success_.clear();
  command_ = DriveCommandFrame{};
  fresh_ = false;
  enabled_ = false;
  safeState();
}

void HardwareDrive::safeState() {
  if (!writeSafeState(io_)) ++counters_.io_errors;
  outputs_live_ = false;
  saturated_.fill(false);
  ++counters_.safe_state_writes;
}

const DriveFeedbackFrame& HardwareDrive::advance() {
  ++counters_.periods;
  const bool read_ok = io_.readInputs(inputs_);
  if (!read_ok) {
    ++counters_.io_errors;
    io_fault_ = true;
    for (size_t j = 0; j < config_.joints.size(); ++j) latch_.latchDriveFault(static_cast<int>(j));
  }
  if (inputs_.estop_pressed) latch_.latchEstop();
  takeCommand(inputs_.estop_pressed);
  io_fault_ = io_fault_ && !read_ok;
  writeOutputs();
  measure(inputs_);
  return feedback_;
}

// The watchdog sees the period; a fault reset clears what no longer has a cause (an
// I/O error that the last read no longer had, a released e-stop).
void HardwareDrive::takeCommand(bool estop_pressed) {
  success_.push(fresh_);
  if (fresh_) {
    watchdog_.fresh();
    ++counters_.commands_applied;
    if (command_.fault_reset) {
      watchdog_.onFaultReset(latch_);
      std::array<bool, kMaxJoints> still{};
      still.fill(io_fault_);
      latch_.reset(still, estop_pressed);
    }
  } else {
    missPeriod();
  }
  fresh_ = false;
  enabled_ = command_.enable && latch_.word() == 0;
}

void HardwareDrive::missPeriod() {
  if (enabled_) ++counters_.missed_periods;  // idle periods without a controller are not missed
  const bool tripped = latch_.watchdog();
  watchdog_.missed(enabled_, feedback_.drive_time_ns, command_, latch_);
  if (!tripped && latch_.watchdog()) ++counters_.watchdog_trips;
}

void HardwareDrive::writeOutputs() {
  if (!enabled_) {
    if (outputs_live_) safeState();  // off now; while off nothing more is written
    return;
  }
  const auto n = static_cast<int>(config_.joints.size());
  bool ok = true;
  if (!outputs_live_) {
    // Torque on before the brakes let go, so that the amplifiers hold the load.
    for (int j = 0; j < n; ++j) ok = io_.writeEnable(j, true) && ok;
    for (int j = 0; j < n; ++j) ok = io_.writeBrake(j, false) && ok;
    outputs_live_ = true;
  }
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<size_t>(j);
    const double limit = config_.joints[k].voltage_limit_v;
    const double v = command_.voltage[k];
    saturated_[k] = std::fabs(v) > limit;
    ok = io_.writeVoltage(j, std::fmax(-limit, std::fmin(limit, v))) && ok;
  }
  if (ok) return;
  ++counters_.io_errors;
  io_fault_ = true;
  for (int j = 0; j < n; ++j) latch_.latchDriveFault(j);
  enabled_ = false;
  safeState();
}

void HardwareDrive::measure(const IoInputs& in) {
  const auto n = static_cast<int>(config_.joints.size());
  feedback_.sequence = command_.sequence;
  feedback_.drive_time_ns = static_cast<int64_t>(counters_.periods) * config_.control_period_ns;
  feedback_.joint_count = n;
  const uint32_t common = (latch_.watchdog() ? status_bit::kWatchdog : 0u) |
                          (latch_.estop() ? status_bit::kEstop : 0u) |
                          (outputs_live_ ? 0u : status_bit::kBrake);
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<size_t>(j);
    feedback_.encoder_counts[k] = in.counts[k];
    feedback_.status[k] = common | (enabled_ ? status_bit::kEnabled : 0u) |
                          (saturated_[k] ? status_bit::kSaturated : 0u) |
                          (latch_.driveFault(j) ? status_bit::kFault : 0u);
  }
  feedback_.sensor_count = 0;
  feedback_.fault_word = latch_.word();
}

}  // namespace hil::bridge
