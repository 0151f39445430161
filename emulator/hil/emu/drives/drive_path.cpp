#include "hil/emu/drives/drive_path.h"

#include <cmath>

#include "hil/wire/command_check.h"

namespace hil::emu {

DrivePath::DrivePath(const DrivePathSetting& setting)
    : setting_(setting),
      watchdog_(setting.watchdog_periods, setting.watchdog_reaction, setting.quick_stop_s) {
  for (const DriveJointSetting& j : setting.joints) drives_.emplace_back(j.drive);
}

bool DrivePath::validate(const DriveCommandFrame& c, WireError& error) const {
  const CommandLimits limits{static_cast<int>(drives_.size()), setting_.interface,
                             setting_.command_range_v};
  return checkCommand(c, limits, last_sequence_, error);
}

void DrivePath::accept(const DriveCommandFrame& c, uint64_t step, const CommandFate& fate) {
  last_sequence_ = c.sequence;
  arrival_ = {c, true, step};
  network_.send(c, step, fate);
}

void DrivePath::countRejected(int64_t now_ns) {
  ++counters_.commands_rejected;
  if (setting_.timing != TimingMode::kLockstep) return;
  ++counters_.missed_periods;
  superviseMissed(now_ns);
}

void DrivePath::superviseMissed(int64_t now_ns) {
  const bool was = latch_.watchdog();
  watchdog_.missed(enabled_, now_ns, command_, latch_);
  if (!was && latch_.watchdog()) ++counters_.watchdog_trips;
}

// True if a fresh command reached the drives in this period.
bool DrivePath::deliver(const FaultEffects& fx, uint64_t step) {
  const DriveNetwork::Delivery d = network_.deliver(step);
  if (d.newest == nullptr) return false;
  command_ = *d.newest;
  counters_.commands_applied += static_cast<uint64_t>(d.delivered);
  if (d.fault_reset) {
    // Clears what no longer has a cause (FaultLatch's rule).
    watchdog_.onFaultReset(latch_);
    latch_.reset(fx.drive_fault_active, fx.estop);
  }
  return true;
}

PlantInput DrivePath::period(const FaultEffects& fx, const PlantState& state) {
  const bool fresh = deliver(fx, state.step);
  success_.push(fresh);
  if (fresh) {
    watchdog_.fresh();
  } else {
    if (enabled_) ++counters_.missed_periods;  // idle periods without a controller are not missed
    superviseMissed(state.time_ns);
  }
  if (fx.estop) latch_.latchEstop();
  const bool tripped = latch_.watchdog();
  const bool quick_stop = watchdog_.quickStopping(tripped, state.time_ns);
  const DriveCommandFrame& cmd = watchdog_.following(command_, tripped);
  if (quick_stop) {
    enabled_ = enabled_ && !latch_.estop();  // powered through the ramp if it was on
  } else {
    enabled_ = cmd.enable && !latch_.estop() && (!tripped || watchdog_.holding());
  }
  PlantInput in;
  for (size_t k = 0; k < drives_.size(); ++k) {
    const int i = static_cast<int>(k);
    if (fx.drive_fault_onset[k]) latch_.latchDriveFault(i);
    if (fx.drive_stuck_onset[k]) stuck_setpoint_[k] = cmd.setpoint(k);
    const bool on = enabled_ && !latch_.driveFault(i);
    // An offset fault is in volts: a digital drive has no analog input to offset.
    const double offset =
        setting_.interface == CommandInterface::kAnalogVoltage ? fx.voltage_offset[k] : 0.0;
    const double v = (fx.drive_stuck[k] ? stuck_setpoint_[k] : cmd.setpoint(k)) + offset;
    DriveOutput out = drives_[k].torque(v, on);
    if (quick_stop && on) out.torque = quickStopTorque(i, out.torque, state.phid[k]);
    in.motor_torque_target[k] = out.torque;
    in.brake[k] = !on && setting_.joints[k].brake;
    drive_status_[k] = out.status | (tripped ? status_bit::kWatchdog : 0u) |
                       (latch_.driveFault(i) ? status_bit::kFault : 0u) |
                       (latch_.estop() ? status_bit::kEstop : 0u) |
                       (in.brake[k] ? status_bit::kBrake : 0u);
  }
  return in;
}

// The drive's own speed loop brings the motor to rest (B phi'' = N tau_m), on top of the
// last torque, which held the load.
double DrivePath::quickStopTorque(int joint, double torque, double phid) const {
  const DriveJointSetting& j = setting_.joints[static_cast<size_t>(joint)];
  const double t_decay = setting_.quick_stop_s / 4.0;
  const double tau = torque - j.reflected_inertia * phid / (j.gear_ratio * t_decay);
  const double rated = j.drive.rated_torque;
  return std::fmax(-rated, std::fmin(rated, tau));
}

void DrivePath::beginSession() {
  last_sequence_ = 0;
  watchdog_.restart();  // drives off; latched faults stay
  command_ = DriveCommandFrame{};
  arrival_.valid = false;
  enabled_ = false;
  network_.clear();
  success_.clear();
}

void DrivePath::reset() {
  beginSession();
  latch_.powerUp();
  for (size_t k = 0; k < drives_.size(); ++k)
    drive_status_[k] = setting_.joints[k].brake ? status_bit::kBrake : 0u;
}

void DrivePath::restart() {
  ++counters_.restarts;
  beginSession();
  latch_.powerUp();
}

void DrivePath::visitCommandState(StateArchive& a, uint32_t format) {
  a(command_);
  if (format == 1) a.skip(sizeof(bool));  // format 1 kept whether a command was fresh
  a(enabled_), a(last_sequence_), a(drive_status_);
  a(arrival_.command), a(arrival_.valid), a(arrival_.step), a(stuck_setpoint_);
}

void DrivePath::visitSupervisionState(StateArchive& a) {
  a(counters_), a(latch_), a(success_);
  watchdog_.visitState(a);
  network_.visitState(a);
}

}  // namespace hil::emu
