#include "hil/faults/fault_catalogue.h"

#include <cmath>
#include <cstdio>

namespace hil {
namespace {

constexpr FaultParamInfo kJoint{"joint", 1, 1, 8, true};
constexpr FaultParamInfo kTracker{"tracker", 1, 1, 8, true};  // among the tracker samples
constexpr FaultParamInfo kAccel{"accel", 1, 1, 8, true};      // among the accelerometers
constexpr FaultParamInfo kProbability{"probability", 1.0, 0.0, 1.0, false};
constexpr double kMaxPeriods = 50;  // the delivery queues' depth leaves room for this

using K = FaultKind;
// The catalogue as data (constant-initialized: no order of static initialization to mind).
constexpr FaultKindInfo kCatalogue[] = {
    {K::kChannelLoss, "channel.loss", "drive commands lost at random", 1, {kProbability}},
    {K::kChannelBurstLoss,
     "channel.burst_loss",
     "commands lost in bursts (Gilbert-Elliott)",
     4,
     {FaultParamInfo{"p_good_to_bad", 0.01, 0, 1, false},
      FaultParamInfo{"p_bad_to_good", 0.2, 0, 1, false},
      FaultParamInfo{"loss_good", 0.0, 0, 1, false}, FaultParamInfo{"loss_bad", 1.0, 0, 1, false}}},
    {K::kChannelDelay,
     "channel.delay",
     "commands reach the drives late",
     1,
     {FaultParamInfo{"periods", 1, 0, kMaxPeriods, true}}},
    {K::kChannelJitter,
     "channel.jitter",
     "commands late by a random number of periods",
     1,
     {FaultParamInfo{"max_periods", 2, 0, kMaxPeriods, true}}},
    {K::kChannelReorder,
     "channel.reorder",
     "a command held back behind the next",
     1,
     {FaultParamInfo{"probability", 0.5, 0, 1, false}}},
    {K::kChannelDuplicate,
     "channel.duplicate",
     "a command delivered twice",
     1,
     {FaultParamInfo{"probability", 0.5, 0, 1, false}}},
    {K::kFeedbackDelay,
     "channel.feedback_delay",
     "feedback (the sensors) late by periods plus jitter",
     2,
     {FaultParamInfo{"periods", 1, 0, kMaxPeriods, true},
      FaultParamInfo{"jitter_periods", 0, 0, kMaxPeriods, true}}},
    {K::kEncoderStuck, "encoder.stuck", "an encoder's count stops changing", 1, {kJoint}},
    {K::kEncoderJump,
     "encoder.jump",
     "an encoder's count jumps",
     2,
     {kJoint, FaultParamInfo{"counts", 1000, -1e12, 1e12, true}}},
    {K::kEncoderMissedCounts,
     "encoder.missed_counts",
     "an encoder loses a fraction of its increments",
     2,
     {kJoint, FaultParamInfo{"fraction", 0.1, 0, 1, false}}},
    {K::kTrackerOcclusion, "tracker.occlusion", "a tracker's samples are invalid", 1, {kTracker}},
    {K::kTrackerNoise,
     "tracker.noise",
     "extra noise on every tracker position",
     1,
     {FaultParamInfo{"std_m", 1e-3, 0, 0.1, false}}},
    {K::kTrackerStale, "tracker.stale", "a tracker repeats its last sample", 1, {kTracker}},
    {K::kTrackerOffset,
     "tracker.offset",
     "the base station moved: every position offset",
     3,
     {FaultParamInfo{"x_m", 0, -1, 1, false}, FaultParamInfo{"y_m", 0, -1, 1, false},
      FaultParamInfo{"z_m", 0, -1, 1, false}}},
    {K::kAccelBias,
     "accel.bias",
     "an accelerometer's reading offset (sensor axes)",
     4,
     {kAccel, FaultParamInfo{"x_mps2", 0, -200, 200, false},
      FaultParamInfo{"y_mps2", 0, -200, 200, false},
      FaultParamInfo{"z_mps2", 0, -200, 200, false}}},
    {K::kAccelDrift,
     "accel.drift",
     "an accelerometer's offset growing from the onset (sensor axes, per second)",
     4,
     {kAccel, FaultParamInfo{"x_mps2_per_s", 0, -100, 100, false},
      FaultParamInfo{"y_mps2_per_s", 0, -100, 100, false},
      FaultParamInfo{"z_mps2_per_s", 0, -100, 100, false}}},
    {K::kAccelStuck, "accel.stuck", "an accelerometer repeats its last sample", 1, {kAccel}},
    {K::kDriveFault, "drive.fault", "a drive faults (latched)", 1, {kJoint}},
    {K::kDriveVoltageOffset,
     "drive.voltage_offset",
     "an offset on a drive's analog input",
     2,
     {kJoint, FaultParamInfo{"volts", 1.0, -10, 10, false}}},
    {K::kDriveStuckOutput,
     "drive.stuck_output",
     "a drive keeps its output from the onset",
     1,
     {kJoint}},
    {K::kDriveEstop, "drive.estop", "emergency stop (latched)", 0, {}},
    {K::kPayloadDrop, "plant.payload_drop", "the payload falls off", 0, {}},
    {K::kEmulatorRestart,
     "emulator.restart",
     "the drive interface restarts; the lease ends",
     0,
     {}},
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const std::vector<FaultKindInfo>& faultCatalogue() {
  static const std::vector<FaultKindInfo> catalogue(std::begin(kCatalogue), std::end(kCatalogue));
  return catalogue;
}

const FaultKindInfo& faultInfo(FaultKind kind) {
  return faultCatalogue()[static_cast<size_t>(kind)];
}

const FaultKindInfo* findFaultKind(std::string_view name) {
  for (const auto& k : faultCatalogue()) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string faultKindNames() {
  std::string s;
  for (const auto& k : faultCatalogue()) {
    if (!s.empty()) s += ", ";
    s += k.name;
  }
  return s;
}

bool makeFaultSpec(const FaultSpecText& t, const std::string& where, FaultSpec& spec,
                   WireError& error) {
  const FaultKindInfo* info = findFaultKind(t.kind);
  if (info == nullptr) {
    error = {ErrorCode::kUnimplemented, where + ": fault kind '" + t.kind.substr(0, 64) +
                                            "' is not in the catalogue (" + faultKindNames() + ")"};
    return false;
  }
  auto fail = [&](const std::string& key, const std::string& what) {
    error = {ErrorCode::kInvalidArgument, where + "." + key + " (" + info->name + "): " + what};
    return false;
  };
  spec = FaultSpec{};
  spec.kind = info->kind;
  if (t.at_time_ns < 0) return fail("at_time", "must not be negative");
  if (t.at_time_ns > 0 && t.at_sequence > 0) {
    return fail("at_sequence", "give a time or a sequence number, not both");
  }
  if (!std::isfinite(t.duration_s) || t.duration_s < 0.0 || t.duration_s > 1e6) {
    return fail("duration_s", "must be within 0..1e6 s (0: one period)");
  }
  if (!std::isfinite(t.period_s) || t.period_s < 0.0 || t.period_s > 1e6) {
    return fail("period_s", "must be within 0..1e6 s (0: no repetition)");
  }
  if (t.period_s > 0.0 && t.duration_s >= t.period_s) {
    return fail("duration_s", "must be shorter than period_s for a periodic fault");
  }
  spec.at_time_ns = t.at_time_ns;
  spec.at_sequence = t.at_sequence;
  spec.duration_ns = std::llround(t.duration_s * 1e9);
  spec.period_ns = std::llround(t.period_s * 1e9);
  for (const auto& [name, value] : t.parameters) {
    bool known = false;
    for (int i = 0; i < info->param_count; ++i) known = known || name == info->params[i].name;
    if (!known) {
      std::string names;
      for (int i = 0; i < info->param_count; ++i) {
        names += (i ? ", " : "") + std::string(info->params[static_cast<size_t>(i)].name);
      }
      return fail(
          name.substr(0, 64),
          "unknown parameter (" + (names.empty() ? std::string("it takes none") : names) + ")");
    }
  }
  for (int i = 0; i < info->param_count; ++i) {
    const FaultParamInfo& p = info->params[static_cast<size_t>(i)];
    const auto it = t.parameters.find(p.name);
    const double v = it == t.parameters.end() ? p.fallback : it->second;
    if (!std::isfinite(v) || v < p.lo || v > p.hi) {
      return fail(p.name, "is " + num(v) + ", outside " + num(p.lo) + ".." + num(p.hi));
    }
    if (p.integer && v != std::round(v)) return fail(p.name, "must be a whole number");
    spec.param[static_cast<size_t>(i)] = v;
  }
  return true;
}

bool makeFaultSchedule(const FaultScheduleText& text, FaultSchedule& schedule, WireError& error) {
  if (text.faults.size() > kMaxFaults) {
    error = {ErrorCode::kInvalidArgument, "a schedule holds at most " + std::to_string(kMaxFaults) +
                                              " faults, not " + std::to_string(text.faults.size())};
    return false;
  }
  FaultSchedule s;
  s.seed = text.seed;
  for (size_t i = 0; i < text.faults.size(); ++i) {
    FaultSpec spec;
    if (!makeFaultSpec(text.faults[i], "faults[" + std::to_string(i) + "]", spec, error)) {
      return false;
    }
    s.faults.push_back(spec);
  }
  schedule = std::move(s);
  return true;
}

}  // namespace hil
