#pragma once
// The emulated drive interface without any sockets: one control period at a time, a
// command's path to the motors (DrivePath: the drive network, the watchdog, the latched
// faults, the drives), the plant, the instruments that measure it (Instruments: encoders,
// sensors, sensor faults, latency) and what the session sets around it (SessionScenario:
// payload, wrench). The servers around it decide *when* a period passes (lockstep or
// realtime). Each period's values pass from one part to the next as arguments.
#include <cmath>
#include <span>
#include <vector>

#include "hil/drive/drive_backend.h"
#include "hil/emu/config/as_built.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/disturbances/wrench_profile.h"
#include "hil/emu/drives/drive_path.h"
#include "hil/emu/faults/fault_injector.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/sensors/instruments.h"
#include "hil/emu/sensors/mounted_sensor.h"
#include "hil/emu/server/session_scenario.h"
#include "hil/emu/server/truth_history.h"
#include "hil/util/state_archive.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::emu {

// The emulator plant as a back end of the shared drive server (hil/drive).
class EmulatorCore : public drive::DriveBackend {
 public:
  // Throws ConfigError (naming the config file and key) if the unit cannot be built.
  explicit EmulatorCore(const EmulatorConfig& config);

  const EmulatorConfig& config() const { return config_; }
  // The unit as built (the configuration with its seeded deviations): for evaluation.
  const PlantModel& plantModel() const { return plant_.model(); }
  HandshakeInfo handshake() const override;
  TimingMode timingMode() const override { return config_.timing_mode; }
  uint64_t periodCount() const override { return state_.step; }
  int dof() const { return plant_.dof(); }
  CommandInterface commandInterface() const { return config_.command_interface; }

  // Checks a command before anything of it reaches the physics: joint count, finite
  // voltages within the accepted range, a sequence number newer than the last one.
  bool validate(const DriveCommandFrame& command, WireError& error) const override {
    return drives_.validate(command, error);
  }
  // Takes a validated command into the drive network: it reaches the drives in the
  // coming period, or later, or never, as the network's latency and faults decide.
  void accept(const DriveCommandFrame& command) override;
  // A rejected command in lockstep: a period without a valid command, for the watchdog.
  void countRejected() override { drives_.countRejected(state_.time_ns); }
  // One control period. Returns the feedback frame for it.
  const DriveFeedbackFrame& advance() override;
  // What the controller gets for the last period (after any feedback latency).
  const DriveFeedbackFrame& feedback() const override { return instruments_.feedback(); }
  // The command the drives follow (the last one delivered).
  const DriveCommandFrame& appliedCommand() const { return drives_.following(); }
  // The command that arrived for the last period, if one did.
  const DriveCommandFrame& receivedCommand() const { return drives_.arrival().command; }
  bool commandReceived() const {
    return drives_.arrival().valid && drives_.arrival().step + 1 == state_.step;
  }

  // Checks and replaces the fault schedule (re-armed: time triggers count from the last
  // reset, those already passed start now). The core keeps the written form: recordings
  // start with it.
  bool setFaultSchedule(const FaultScheduleText& schedule, WireError& error);
  const FaultScheduleText& faultScheduleText() const { return schedule_text_; }
  size_t faultCount() const { return faults_.size(); }
  // True once after a period in which an emulator.restart fault struck: the channel
  // ends the lease.
  bool takeRestart() override {
    const bool r = restart_pending_;
    restart_pending_ = false;
    return r;
  }
  uint32_t faultWord() const { return drives_.faultWord(); }
  double commandSuccessRate() const { return drives_.commandSuccessRate(); }

  // A new controller session: drives off, sequence numbering starts again. Latched
  // faults stay (FaultLatch): only a command with fault_reset clears them.
  void beginSession() override;
  bool validateJointPositions(const std::vector<double>& q, WireError& error) const;
  // Back to rest at `q` (the configured home if empty) in static equilibrium, with no
  // external force (the payload stays attached).
  std::vector<double> reset(const std::vector<double>& q);
  // What the session sets, each false (and why) for what it refuses, then unchanged:
  // a payload at the flange, within [0, SessionScenario::kMaxPayloadKg];
  bool setPayload(double mass_kg, WireError& error) {
    return SessionScenario::setPayload(mass_kg, state_, error);
  }
  // a force profile from its start time on (now, if that has passed; wrench().start_ns),
  // until replaced, on a link the robot has;
  bool setWrench(WrenchProfile profile, WireError& error) {
    return scenario_.setWrench(std::move(profile), state_.time_ns, error);
  }
  const WrenchProfile& wrench() const { return scenario_.wrench(); }
  // the scenario's probe with its zero where the link point is now (that point into
  // `target`): a link, a point within 3 m, a non-zero axis, range (0, 0.1] m, noise
  // [0, 1e-3] m.
  bool setProbe(const ProbeSetting& s, Eigen::Vector3d& target, WireError& error) {
    return instruments_.mountProbe(s, plant_, state_, target, error);
  }
  void removeProbe() { instruments_.unmountProbe(); }
  double payload() const { return state_.payload_kg; }
  bool drivesEnabled() const { return drives_.enabled(); }
  bool watchdogTripped() const { return drives_.watchdogTripped(); }
  // True once after the period in which the watchdog tripped: the channel ends the lease.
  bool takeWatchdogTrip() override { return drives_.takeWatchdogTrip(); }

  const PlantState& state() const { return state_; }
  FlangeTruth flange() const { return plant_.flange(state_); }
  const TruthHistory& history() const { return history_; }
  const CoreCounters& counters() const { return drives_.counters(); }
  uint64_t commandsLost() const { return drives_.commandsLost(); }
  uint64_t staleDeliveries() const { return drives_.staleDeliveries(); }

  // Everything the next periods depend on, versioned (emulator_core_snapshot.cpp): the
  // plant, the drives' and the watchdog's state, the drive channel, the fault schedule's
  // progress and latched faults, every sensor's noise stream and queue, the delay line,
  // wrench, probe, step and clock. Restored into a core built from the same config with
  // the same fault schedule set, the periods that follow are bit-identical to the
  // original run's. Not in it: the ground-truth history before the snapshot's period.
  std::vector<uint8_t> snapshot() const;
  // The same into `out` (cleared first): no heap allocation while its capacity lasts,
  // which snapshotCapacity() bounds until the wrench is set again.
  void snapshotInto(std::vector<uint8_t>& out) const;
  size_t snapshotCapacity() const;
  // False (and why) for a snapshot of another format, arm, sensor set or fault schedule,
  // or one that is damaged; the state is then unchanged.
  bool restore(std::span<const uint8_t> snapshot, WireError& error);
  // Format 2 adds the plant's joint torques and drops two values that were never read
  // back; format 1 snapshots (recordings made before) still restore.
  static constexpr uint32_t kSnapshotVersion = 2;

 private:
  EmulatorCore(const EmulatorConfig& config, const AsBuilt& as_built);
  void visitState(StateArchive& a, uint32_t format);
  const DriveFeedbackFrame& measure(const FlangeTruth& flange);

  EmulatorConfig config_;
  ArmPlant plant_;
  PlantState state_;
  DrivePath drives_;
  Instruments instruments_;
  SessionScenario scenario_;
  FaultInjector faults_;
  FaultScheduleText schedule_text_;
  TruthHistory history_;
  bool restart_pending_ = false;  // an emulator.restart struck: the server takes it
};

}  // namespace hil::emu
