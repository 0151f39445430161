#pragma once
// The emulated drive interface without any sockets: validates commands, runs drives,
// plant and sensors one control period at a time and produces the feedback frame. The
// servers around it decide *when* a period passes (lockstep or realtime).
#include <memory>
#include <vector>

#include "config/as_built.h"
#include "config/emulator_config.h"
#include "disturbances/wrench_profile.h"
#include "drives/drive.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"
#include "plant/arm_plant.h"
#include "sensors/displacement_probe.h"
#include "sensors/encoder.h"
#include "sensors/tracker.h"
#include "server/truth_history.h"

namespace hil::emu {

struct CoreCounters {
  uint64_t commands_applied = 0;
  uint64_t commands_rejected = 0;
  uint64_t watchdog_trips = 0;
  uint64_t missed_periods = 0;  // periods without a valid command while a controller ran
};

class EmulatorCore {
 public:
  explicit EmulatorCore(const EmulatorConfig& config);

  const EmulatorConfig& config() const { return config_; }
  // The unit as built (the configuration with its seeded deviations): for evaluation.
  const PlantModel& plantModel() const { return plant_.model(); }
  HandshakeInfo handshake() const;
  int dof() const { return plant_.dof(); }

  // Checks a command before anything of it reaches the physics: joint count, finite
  // voltages within the accepted range, a sequence number newer than the last one.
  bool validate(const DriveCommandFrame& command, WireError& error) const;
  // Takes a validated command as the one the drives follow from the next period on.
  void latch(const DriveCommandFrame& command);
  // A rejected command in lockstep: a period without a valid command, for the watchdog.
  void countRejected();
  // One control period. Returns the feedback frame for it.
  const DriveFeedbackFrame& advance();
  const DriveFeedbackFrame& feedback() const { return feedback_; }
  // The command the drives follow (the last one latched).
  const DriveCommandFrame& appliedCommand() const { return command_; }

  // A new controller session: drives off, sequence numbering starts again, watchdog
  // fault cleared (re-enabling needs a new handshake, as on a real drive).
  void beginSession();
  bool validateJointPositions(const std::vector<double>& q, WireError& error) const;
  // Back to rest at `q` (the configured home if empty) in static equilibrium, with no
  // external force (the payload stays attached).
  std::vector<double> reset(const std::vector<double>& q);
  void setPayload(double mass_kg) { state_.payload_kg = mass_kg; }
  // From the profile's start time on (now, if that has passed), until replaced.
  void setWrench(const WrenchProfile& profile) { wrench_ = profile; }
  const WrenchProfile& wrench() const { return wrench_; }
  // Mounts the probe with its zero where the link point is now; returns that point.
  Eigen::Vector3d setProbe(const ProbeSetting& s);
  void removeProbe() { probe_.remove(); }
  double payload() const { return state_.payload_kg; }
  bool drivesEnabled() const { return enabled_; }
  bool watchdogTripped() const { return watchdog_tripped_; }

  const PlantState& state() const { return state_; }
  FlangeTruth flange() { return plant_.flange(state_); }
  const TruthHistory& history() const { return history_; }
  const CoreCounters& counters() const { return counters_; }

 private:
  void recordTruthAndFeedback(const FlangeTruth& flange);
  void tripWatchdogIfDue();

  EmulatorConfig config_;
  AsBuilt as_built_;
  ArmPlant plant_;
  std::vector<Drive> drives_;
  std::vector<Encoder> encoders_;
  Tracker tracker_;
  PlantState state_;
  PlantInput input_;
  WrenchProfile wrench_;
  DisplacementProbe probe_;
  DriveCommandFrame command_;
  bool fresh_command_ = false;
  bool enabled_ = false;
  bool watchdog_tripped_ = false;
  uint32_t missed_periods_ = 0;
  uint64_t last_sequence_ = 0;
  std::array<uint32_t, kMaxJoints> drive_status_{};
  TruthHistory history_;
  DriveFeedbackFrame feedback_;
  CoreCounters counters_;
};

}  // namespace hil::emu
