#pragma once
// The state of a fault schedule while the emulator runs: which faults are active in the
// current period, their onsets, and the random draws they make. Each scheduled fault
// has its own random stream, seeded from the schedule's seed and its index, so that the
// same seed and the same commands give the same faults bit for bit, whatever else is
// scheduled. Fixed-size: nothing here allocates once a schedule is set.
#include <array>
#include <cstdint>

#include "hil/faults/fault_catalogue.h"
#include "hil/util/rng.h"
#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::emu {

// What the active faults do in one period (the drive channel's draws are per command).
struct FaultEffects {
  int feedback_delay = 0;  // periods
  std::array<bool, kMaxJoints> encoder_stuck{};
  std::array<double, kMaxJoints> encoder_missed_fraction{};
  std::array<int64_t, kMaxJoints> encoder_jump{};  // counts, at an onset
  std::array<bool, kMaxSensors> tracker_occluded{};
  std::array<bool, kMaxSensors> tracker_stale{};
  double tracker_noise_m = 0.0;
  std::array<double, 3> tracker_offset_m{};
  std::array<std::array<double, 3>, kMaxSensors> accel_offset{};  // m/s^2, sensor axes
  std::array<bool, kMaxSensors> accel_stuck{};
  std::array<bool, kMaxJoints> drive_fault_onset{};
  std::array<bool, kMaxJoints> drive_fault_active{};
  std::array<bool, kMaxJoints> drive_stuck{};
  std::array<bool, kMaxJoints> drive_stuck_onset{};
  std::array<double, kMaxJoints> voltage_offset{};
  bool estop = false;
  bool payload_drop = false;  // at an onset
  bool restart = false;       // at an onset
};

// What happens to one command on its way to the drives.
struct CommandFate {
  bool lost = false;
  int delay_periods = 0;
  bool held_back = false;  // delivered after the command that follows it
  bool duplicated = false;
};

struct ChannelLatency {
  int command_periods = 0;
  int command_jitter_periods = 0;
  int feedback_periods = 0;
  int feedback_jitter_periods = 0;
  uint64_t seed = 1;
};

class FaultInjector {
 public:
  // What a schedule's joint, tracker and accelerometer numbers are checked against.
  struct Targets {
    int joints = 0, trackers = 0, accelerometers = 0;
  };
  // False + error if a number is outside its target's count.
  bool setSchedule(const FaultSchedule& schedule, const Targets& targets, WireError& error);
  void setLatency(const ChannelLatency& latency) { latency_ = latency; }
  size_t size() const { return count_; }
  // Triggers and random streams from the start (at a reset).
  void arm();

  // A command arrived for the period that starts at `time_ns`.
  CommandFate onCommand(uint64_t sequence, int64_t time_ns);
  // At the start of each period: which faults are active and what they do.
  const FaultEffects& beginPeriod(int64_t time_ns, int64_t period_ns);
  const FaultEffects& effects() const { return effects_; }
  // A standard normal deviate for tracker.noise (its own stream).
  double normal() { return noise_rng_.normal(); }
  // The schedule set and the channel's latency, field by field (a snapshot fits only
  // the schedule it was taken with).
  uint64_t fingerprint() const {
    uint64_t h = fnv1a(&seed_, sizeof seed_);
    h = fnv1a(&latency_, sizeof latency_, h);
    for (size_t i = 0; i < count_; ++i) {
      const FaultSpec& f = faults_[i].spec;
      h = fnv1a(&f.kind, sizeof f.kind, h), h = fnv1a(&f.at_time_ns, sizeof f.at_time_ns, h);
      h = fnv1a(&f.at_sequence, sizeof f.at_sequence, h);
      h = fnv1a(&f.duration_ns, sizeof f.duration_ns, h);
      h = fnv1a(&f.period_ns, sizeof f.period_ns, h), h = fnv1a(f.param.data(), sizeof f.param, h);
    }
    return h;
  }
  // The progress of the schedule set (its faults come from setSchedule, not from here).
  void visitState(StateArchive& a) {
    for (size_t i = 0; i < count_; ++i) {
      Instance& f = faults_[i];
      a(f.rng), a(f.triggered), a(f.start_ns), a(f.active), a(f.was_active), a(f.bad_state);
    }
    a(latency_rng_), a(noise_rng_), a(last_period_ns_), a(effects_);
  }

 private:
  struct Instance {
    FaultSpec spec;
    Rng rng;
    bool triggered = false;
    int64_t start_ns = 0;
    bool active = false;
    bool was_active = false;
    bool bad_state = false;  // Gilbert-Elliott
  };
  bool activeAt(const Instance& f, int64_t time_ns, int64_t period_ns) const;
  void applyActive(Instance& f, int64_t time_ns, double& noise_var);
  bool applySensorFault(Instance& f, int64_t time_ns, double& noise_var);
  bool applyUnitFault(Instance& f);

  std::array<Instance, kMaxFaults> faults_;
  size_t count_ = 0;
  uint64_t seed_ = 1;
  ChannelLatency latency_;
  Rng latency_rng_;
  Rng noise_rng_;
  int64_t last_period_ns_ = 1'000'000;
  FaultEffects effects_;
};

}  // namespace hil::emu
