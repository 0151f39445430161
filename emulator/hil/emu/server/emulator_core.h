#pragma once
// The emulated drive interface without any sockets: validates commands, runs drives,
// plant and sensors one control period at a time and produces the feedback frame. The
// servers around it decide *when* a period passes (lockstep or realtime). Its jobs are
// parts of their own: the drive network (CommandChannel), the watchdog (DriveWatchdog)
// and the latched faults (FaultLatch), the sensors (the scenario's list), the sensor
// faults (SensorFaultStage) and the sensor latency (FeedbackDelayLine).
#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include "hil/drive/drive_backend.h"
#include "hil/drive/drive_watchdog.h"
#include "hil/drive/fault_latch.h"
#include "hil/drive/success_window.h"
#include "hil/emu/config/as_built.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/disturbances/wrench_profile.h"
#include "hil/emu/drives/drive.h"
#include "hil/emu/faults/fault_injector.h"
#include "hil/emu/faults/sensor_fault_stage.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/sensors/displacement_probe.h"
#include "hil/emu/sensors/encoder.h"
#include "hil/emu/sensors/sensor.h"
#include "hil/emu/server/command_channel.h"
#include "hil/emu/server/feedback_delay_line.h"
#include "hil/emu/server/truth_history.h"
#include "hil/util/state_archive.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::emu {

using drive::DriveWatchdog;
using drive::FaultLatch;

struct CoreCounters {
  uint64_t commands_applied = 0;
  uint64_t commands_rejected = 0;
  uint64_t watchdog_trips = 0;
  uint64_t missed_periods = 0;  // periods without a valid command while a controller ran
  uint64_t restarts = 0;
};

using drive::SuccessWindow;

// The emulator plant as a back end of the shared drive server (hil/drive).
class EmulatorCore : public drive::DriveBackend {
 public:
  // Throws ConfigError (naming the config file) if the unit cannot be built from it.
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
  bool validate(const DriveCommandFrame& command, WireError& error) const override;
  // Takes a validated command into the drive channel: it reaches the drives in the
  // coming period, or later, or never, as the channel's latency and faults decide.
  void latch(const DriveCommandFrame& command) override;
  // A rejected command in lockstep: a period without a valid command, for the watchdog.
  void countRejected() override;
  // One control period. Returns the feedback frame for it.
  const DriveFeedbackFrame& advance() override;
  // What the controller gets for the last period (after any feedback latency).
  const DriveFeedbackFrame& feedback() const override { return *delivered_; }
  // The command the drives follow (the last one delivered).
  const DriveCommandFrame& appliedCommand() const { return command_; }
  // The command that arrived for the last period, if one did.
  const DriveCommandFrame& receivedCommand() const { return received_; }
  bool commandReceived() const { return received_valid_ && received_for_step_ + 1 == state_.step; }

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
  uint32_t faultWord() const { return latch_.word(); }
  double commandSuccessRate() const { return success_.rate(); }

  // A new controller session: drives off, sequence numbering starts again. Latched
  // faults stay (FaultLatch): only a command with fault_reset clears them.
  void beginSession() override;
  bool validateJointPositions(const std::vector<double>& q, WireError& error) const;
  // Back to rest at `q` (the configured home if empty) in static equilibrium, with no
  // external force (the payload stays attached).
  std::vector<double> reset(const std::vector<double>& q);
  // A payload at the flange, within [0, kMaxPayloadKg]; false (and why) otherwise.
  static constexpr double kMaxPayloadKg = 50.0;
  bool setPayload(double mass_kg, WireError* error = nullptr);
  // From the profile's start time on (now, if that has passed), until replaced. Returns
  // the start time, or -1 (and why) for a link the robot does not have.
  int64_t setWrench(WrenchProfile profile, WireError& error);
  const WrenchProfile& wrench() const { return wrench_; }
  // Mounts the scenario's probe with its zero where the link point is now; returns that
  // point. False (and why) if the scenario has no probe or the setting is out of range
  // (link, a point within 3 m, a non-zero axis, range (0, 0.1] m, noise [0, 1e-3] m).
  bool setProbe(ProbeSetting s, Eigen::Vector3d& target, WireError& error);
  void removeProbe();
  double payload() const { return state_.payload_kg; }
  bool drivesEnabled() const { return enabled_; }
  bool watchdogTripped() const { return latch_.watchdog(); }
  // True once after the period in which the watchdog tripped: the channel ends the lease.
  bool takeWatchdogTrip() override { return watchdog_.takeTrip(); }

  const PlantState& state() const { return state_; }
  FlangeTruth flange() { return plant_.flange(state_); }
  const TruthHistory& history() const { return history_; }
  const CoreCounters& counters() const { return counters_; }
  uint64_t commandsLost() const { return channel_.lost(); }
  uint64_t staleDeliveries() const { return channel_.stale(); }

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
  static constexpr uint32_t kSnapshotVersion = 1;

 private:
  void visitState(StateArchive& a);
  void visitWrench(StateArchive& a);
  void buildSensors();
  void measure(const FlangeTruth& flange);
  void deliverDueCommands();
  void driveOutputs(const FaultEffects& fx);

  EmulatorConfig config_;
  AsBuilt as_built_;
  ArmPlant plant_;
  std::vector<Drive> drives_;
  std::vector<Encoder> encoders_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  std::vector<SensorInfo> sensor_infos_;
  DisplacementProbe* probe_ = nullptr;  // the scenario's probe, if it has one
  int probe_sample_ = -1;
  std::unique_ptr<SensorFaultStage> sensor_faults_;
  PlantState state_;
  PlantInput input_;
  WrenchProfile wrench_;
  DriveCommandFrame command_;
  bool fresh_command_ = false;
  bool enabled_ = false;
  uint64_t last_sequence_ = 0;
  std::array<uint32_t, kMaxJoints> drive_status_{};
  TruthHistory history_;
  CommandChannel channel_;
  DriveCommandFrame received_;
  bool received_valid_ = false;
  uint64_t received_for_step_ = 0;  // the step of the period it arrived for
  FaultInjector faults_;
  FaultScheduleText schedule_text_;
  FaultLatch latch_;
  DriveWatchdog watchdog_;
  std::array<double, kMaxJoints> stuck_setpoint_{};  // V or per mille
  bool restart_pending_ = false;
  SuccessWindow success_;
  FeedbackDelayLine delay_line_;
  DriveFeedbackFrame feedback_;  // the period just measured, before latency
  const DriveFeedbackFrame* delivered_ = &feedback_;
  CoreCounters counters_;
};

}  // namespace hil::emu
