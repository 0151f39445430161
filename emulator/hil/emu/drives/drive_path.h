#pragma once
// The command's path from the drive interface to the motor torques: the sequence check,
// the emulated drive network (DriveNetwork), the watchdog and its reaction (a quick
// stop), the latched faults (FaultLatch), the drive faults and the servo drives. A
// command arrives by accept(), at any time; period() then takes what the network
// delivers and returns the plant's input for the period. Nothing allocates after
// construction.
#include <array>
#include <cstdint>
#include <vector>

#include "hil/drive/drive_watchdog.h"
#include "hil/drive/fault_latch.h"
#include "hil/drive/success_window.h"
#include "hil/emu/drives/drive.h"
#include "hil/emu/drives/drive_network.h"
#include "hil/emu/faults/fault_injector.h"
#include "hil/emu/plant/plant_state.h"
#include "hil/util/state_archive.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::emu {

struct CoreCounters {
  uint64_t commands_applied = 0;
  uint64_t commands_rejected = 0;
  uint64_t watchdog_trips = 0;
  uint64_t missed_periods = 0;  // periods without a valid command while a controller ran
  uint64_t restarts = 0;
};

// The newest command that came in, and for which period.
struct CommandArrival {
  DriveCommandFrame command;
  bool valid = false;
  uint64_t step = 0;  // the plant's step when it arrived (it is for the period that follows)
};

// One joint's drive as built, what its quick stop brakes, whether the joint has a brake.
struct DriveJointSetting {
  DriveParams drive;
  double reflected_inertia = 0.0, gear_ratio = 1.0;  // as built
  bool brake = false;                                // as configured
};

struct DrivePathSetting {
  CommandInterface interface = CommandInterface::kAnalogVoltage;
  double command_range_v = 12.0;  // analog: accepted, the drive clamps inside it
  TimingMode timing = TimingMode::kLockstep;
  uint32_t watchdog_periods = 20;
  drive::WatchdogReaction watchdog_reaction = drive::WatchdogReaction::kTorqueOff;
  double quick_stop_s = 0.2;
  std::vector<DriveJointSetting> joints;
};

class DrivePath {
 public:
  explicit DrivePath(const DrivePathSetting& setting);

  // Joint count, finite setpoints within range, a sequence number newer than the last.
  bool validate(const DriveCommandFrame& command, WireError& error) const;
  // A validated command arrives for the period after step `step`; `fate` is what the
  // network does to it.
  void accept(const DriveCommandFrame& command, uint64_t step, const CommandFate& fate);
  // A rejected command in lockstep: a period without a valid command, for the watchdog.
  void countRejected(int64_t now_ns);
  // The period that starts at `state`: the commands due, the watchdog, the faults'
  // effects on the drives. Returns the motor torques and brakes (no external force).
  PlantInput period(const FaultEffects& fx, const PlantState& state);

  // A new controller session: drives off, nothing in flight, numbering starts again;
  // latched faults stay (only a command with fault_reset clears them).
  void beginSession();
  // The testbed starts again (a reset): a new session, no latched fault, the brakes on.
  void reset();
  // The drive interface comes back up (an emulator.restart fault): drives off, nothing
  // in flight, latched faults gone as after a power cycle.
  void restart();

  const DriveCommandFrame& following() const { return command_; }
  const CommandArrival& arrival() const { return arrival_; }
  const std::array<uint32_t, kMaxJoints>& status() const { return drive_status_; }
  uint32_t faultWord() const { return latch_.word(); }
  bool enabled() const { return enabled_; }
  bool watchdogTripped() const { return latch_.watchdog(); }
  bool takeWatchdogTrip() { return watchdog_.takeTrip(); }
  double commandSuccessRate() const { return success_.rate(); }
  const CoreCounters& counters() const { return counters_; }
  uint64_t commandsLost() const { return network_.lost(); }
  uint64_t staleDeliveries() const { return network_.stale(); }

  // The snapshot's two parts, in the order the snapshot format lists them (the feedback
  // frame sits between them); `format` 1 is read only (emulator_core_snapshot.cpp).
  void visitCommandState(StateArchive& a, uint32_t format);
  void visitSupervisionState(StateArchive& a);

 private:
  bool deliver(const FaultEffects& fx, uint64_t step);
  void superviseMissed(int64_t now_ns);
  double quickStopTorque(int joint, double torque, double phid) const;

  DrivePathSetting setting_;
  std::vector<Drive> drives_;
  DriveNetwork network_;
  drive::DriveWatchdog watchdog_;
  drive::FaultLatch latch_;
  drive::SuccessWindow success_;
  DriveCommandFrame command_;  // the command the drives follow (the last one delivered)
  CommandArrival arrival_;
  uint64_t last_sequence_ = 0;
  bool enabled_ = false;
  std::array<uint32_t, kMaxJoints> drive_status_{};
  std::array<double, kMaxJoints> stuck_setpoint_{};  // V or per mille
  CoreCounters counters_;
};

}  // namespace hil::emu
