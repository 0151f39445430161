#include "hil/emu/faults/fault_injector.h"

#include <algorithm>
#include <cmath>

namespace hil::emu {
namespace {

// A uniform whole number in 0..n.
int uniformUpTo(Rng& rng, int n) {
  if (n <= 0) return 0;
  return std::min(n, static_cast<int>(rng.uniform() * (n + 1)));
}

size_t index(double one_based) {
  return static_cast<size_t>(one_based) - 1;
}

}  // namespace

bool FaultInjector::setSchedule(const FaultSchedule& s, const Targets& targets, WireError& error) {
  if (s.faults.size() > kMaxFaults) {
    error = {ErrorCode::kInvalidArgument, "too many faults"};
    return false;
  }
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const FaultSpec& f = s.faults[i];
    const FaultKindInfo& info = faultInfo(f.kind);
    for (int p = 0; p < info.param_count; ++p) {
      const std::string name = info.params[static_cast<size_t>(p)].name;
      const double v = f.param[static_cast<size_t>(p)];
      const bool indexed = name == "joint" || name == "tracker" || name == "accel";
      const int limit = name == "joint"     ? targets.joints
                        : name == "tracker" ? targets.trackers
                                            : targets.accelerometers;
      if (indexed && v > limit) {
        error = {ErrorCode::kOutOfRange,
                 "faults[" + std::to_string(i) + "]." + name + " (" + info.name +
                     "): " + std::to_string(static_cast<int>(v)) +
                     (limit == 0 ? " names a sensor this scenario does not have"
                                 : " is outside 1.." + std::to_string(limit) + " on this robot")};
        return false;
      }
    }
  }
  count_ = s.faults.size();
  seed_ = s.seed;
  for (size_t i = 0; i < count_; ++i) faults_[i].spec = s.faults[i];
  arm();
  return true;
}

void FaultInjector::arm() {
  for (size_t i = 0; i < count_; ++i) {
    Instance& f = faults_[i];
    f.rng.reseed(seed_ ^ (0x9E3779B97F4A7C15ull * (i + 1)));
    f.triggered = f.spec.at_sequence == 0;
    f.start_ns = f.spec.at_time_ns;
    f.active = f.was_active = f.bad_state = false;
  }
  latency_rng_.reseed(latency_.seed);
  noise_rng_.reseed(seed_ ^ 0xD1B54A32D192ED03ull);
  effects_ = FaultEffects{};
}

bool FaultInjector::activeAt(const Instance& f, int64_t t, int64_t period_ns) const {
  if (!f.triggered || t < f.start_ns) return false;
  const int64_t window = std::max(f.spec.duration_ns, period_ns);
  const int64_t since = t - f.start_ns;
  return f.spec.period_ns > 0 ? since % f.spec.period_ns < window : since < window;
}

CommandFate FaultInjector::onCommand(uint64_t sequence, int64_t time_ns) {
  CommandFate fate;
  fate.delay_periods =
      latency_.command_periods + uniformUpTo(latency_rng_, latency_.command_jitter_periods);
  for (size_t i = 0; i < count_; ++i) {
    Instance& f = faults_[i];
    if (!f.triggered && sequence >= f.spec.at_sequence) {
      f.triggered = true;
      f.start_ns = time_ns;
    }
    if (!activeAt(f, time_ns, last_period_ns_)) continue;
    const auto& p = f.spec.param;
    switch (f.spec.kind) {
      case FaultKind::kChannelLoss:
        fate.lost = fate.lost || f.rng.uniform() < p[0];
        break;
      case FaultKind::kChannelBurstLoss: {
        // Gilbert-Elliott: the state moves first, then the loss of this command.
        const double u = f.rng.uniform();
        f.bad_state = f.bad_state ? !(u < p[1]) : u < p[0];
        fate.lost = fate.lost || f.rng.uniform() < (f.bad_state ? p[3] : p[2]);
        break;
      }
      case FaultKind::kChannelDelay:
        fate.delay_periods += static_cast<int>(p[0]);
        break;
      case FaultKind::kChannelJitter:
        fate.delay_periods += uniformUpTo(f.rng, static_cast<int>(p[0]));
        break;
      case FaultKind::kChannelReorder:
        fate.held_back = fate.held_back || f.rng.uniform() < p[0];
        break;
      case FaultKind::kChannelDuplicate:
        fate.duplicated = fate.duplicated || f.rng.uniform() < p[0];
        break;
      default:
        break;
    }
  }
  return fate;
}

const FaultEffects& FaultInjector::beginPeriod(int64_t time_ns, int64_t period_ns) {
  last_period_ns_ = period_ns;
  FaultEffects& e = effects_;
  e = FaultEffects{};
  e.feedback_delay =
      latency_.feedback_periods + uniformUpTo(latency_rng_, latency_.feedback_jitter_periods);
  double noise_var = 0.0;
  for (size_t i = 0; i < count_; ++i) {
    Instance& f = faults_[i];
    f.was_active = f.active;
    f.active = activeAt(f, time_ns, period_ns);
    if (f.active) applyActive(f, time_ns, noise_var);
  }
  e.tracker_noise_m = std::sqrt(noise_var);
  return e;
}

// What one active fault does in this period (the drive channel's act per command).
void FaultInjector::applyActive(Instance& f, int64_t time_ns, double& noise_var) {
  if (!applySensorFault(f, time_ns, noise_var)) (void)applyUnitFault(f);
}

// Encoders, trackers, accelerometers.
bool FaultInjector::applySensorFault(Instance& f, int64_t time_ns, double& noise_var) {
  FaultEffects& e = effects_;
  const bool onset = !f.was_active;
  const auto& p = f.spec.param;
  switch (f.spec.kind) {
    case FaultKind::kEncoderStuck:
      e.encoder_stuck[index(p[0])] = true;
      break;
    case FaultKind::kEncoderJump:
      if (onset) e.encoder_jump[index(p[0])] += static_cast<int64_t>(p[1]);
      break;
    case FaultKind::kEncoderMissedCounts:
      e.encoder_missed_fraction[index(p[0])] =
          std::max(e.encoder_missed_fraction[index(p[0])], p[1]);
      break;
    case FaultKind::kTrackerOcclusion:
      e.tracker_occluded[index(p[0])] = true;
      break;
    case FaultKind::kTrackerNoise:
      noise_var += p[0] * p[0];
      break;
    case FaultKind::kTrackerStale:
      e.tracker_stale[index(p[0])] = true;
      break;
    case FaultKind::kTrackerOffset:
      for (size_t a = 0; a < 3; ++a) e.tracker_offset_m[a] += p[a];
      break;
    case FaultKind::kAccelBias:
      for (size_t a = 0; a < 3; ++a) e.accel_offset[index(p[0])][a] += p[a + 1];
      break;
    case FaultKind::kAccelDrift: {
      const int64_t since = time_ns - f.start_ns;
      const int64_t in_window = f.spec.period_ns > 0 ? since % f.spec.period_ns : since;
      const double t = static_cast<double>(in_window) * 1e-9;
      for (size_t a = 0; a < 3; ++a) e.accel_offset[index(p[0])][a] += p[a + 1] * t;
      break;
    }
    case FaultKind::kAccelStuck:
      e.accel_stuck[index(p[0])] = true;
      break;
    default:
      return false;
  }
  return true;
}

// Drives, the plant, the drive interface, the feedback path.
bool FaultInjector::applyUnitFault(Instance& f) {
  FaultEffects& e = effects_;
  const bool onset = !f.was_active;
  const auto& p = f.spec.param;
  switch (f.spec.kind) {
    case FaultKind::kFeedbackDelay:
      e.feedback_delay += static_cast<int>(p[0]) + uniformUpTo(f.rng, static_cast<int>(p[1]));
      break;
    case FaultKind::kDriveFault:
      e.drive_fault_active[index(p[0])] = true;
      e.drive_fault_onset[index(p[0])] = e.drive_fault_onset[index(p[0])] || onset;
      break;
    case FaultKind::kDriveVoltageOffset:
      e.voltage_offset[index(p[0])] += p[1];
      break;
    case FaultKind::kDriveStuckOutput:
      e.drive_stuck[index(p[0])] = true;
      e.drive_stuck_onset[index(p[0])] = e.drive_stuck_onset[index(p[0])] || onset;
      break;
    case FaultKind::kDriveEstop:
      e.estop = true;
      break;
    case FaultKind::kPayloadDrop:
      e.payload_drop = e.payload_drop || onset;
      break;
    case FaultKind::kEmulatorRestart:
      e.restart = e.restart || onset;
      break;
    default:
      return false;
  }
  return true;
}

}  // namespace hil::emu
