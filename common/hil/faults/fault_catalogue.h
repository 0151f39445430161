#pragma once
// The catalogue of faults the emulator can inject, and a fault schedule as plain data.
// A fault is scheduled by emulated time or by the arrival of a command's sequence
// number; it lasts one period (one-shot), a duration, or repeats with a period. Its
// parameters are checked here against the catalogue, so that the emulator, hilctl and
// the Python client refuse the same things with the same messages.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "hil/wire/error_code.h"

namespace hil {

enum class FaultKind : uint8_t {
  kChannelLoss,          // drive commands lost at random (Bernoulli)
  kChannelBurstLoss,     // lost in bursts (Gilbert-Elliott two-state channel)
  kChannelDelay,         // commands reach the drives `periods` late
  kChannelJitter,        // ... 0..max_periods late, drawn per command
  kChannelReorder,       // a command is held back behind the next one
  kChannelDuplicate,     // a command arrives twice
  kFeedbackDelay,        // feedback leaves `periods` (+ jitter) late: sensor latency
  kEncoderStuck,         // the count stops changing
  kEncoderJump,          // the count jumps by `counts` (once, at the onset)
  kEncoderMissedCounts,  // a fraction of the increments is lost
  kTrackerOcclusion,     // a tracker's samples are invalid
  kTrackerNoise,         // extra Gaussian noise on every tracker position
  kTrackerStale,         // a tracker repeats its last sample (old time stamp, still valid)
  kTrackerOffset,        // the base station moved: every position is offset
  kAccelBias,            // an accelerometer's reading offset (sensor frame)
  kAccelDrift,           // ... offset growing at a rate from the onset
  kAccelStuck,           // an accelerometer repeats its last sample
  kDriveFault,           // a drive faults: no torque, latched until a fault reset
  kDriveVoltageOffset,   // an analog offset on a drive's input
  kDriveStuckOutput,     // a drive keeps the output it had at the onset
  kDriveEstop,           // emergency stop: all torque off, brakes on, latched
  kPayloadDrop,          // the payload falls off (once, at the onset)
  kEmulatorRestart,      // the drive interface restarts: drives off, the lease ends
  kCount
};

inline constexpr int kMaxFaultParams = 4;
inline constexpr size_t kMaxFaults = 32;

struct FaultParamInfo {
  const char* name = nullptr;
  double fallback = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  bool integer = false;
};

struct FaultKindInfo {
  FaultKind kind;
  const char* name;
  const char* what;
  int param_count;
  std::array<FaultParamInfo, kMaxFaultParams> params;
};

// A fault as it is written (YAML, the session protocol): parameters by name.
struct FaultSpecText {
  std::string kind;
  int64_t at_time_ns = 0;
  uint64_t at_sequence = 0;
  double duration_s = 0.0;
  double period_s = 0.0;
  std::map<std::string, double> parameters;
};

struct FaultScheduleText {
  uint64_t seed = 1;
  std::vector<FaultSpecText> faults;
};

// A checked fault: parameters in the catalogue's order, times in emulated ns.
struct FaultSpec {
  FaultKind kind = FaultKind::kChannelLoss;
  int64_t at_time_ns = 0;
  uint64_t at_sequence = 0;  // > 0: from the arrival of this command on (not at_time)
  int64_t duration_ns = 0;   // 0: one period
  int64_t period_ns = 0;     // > 0: the window repeats every period
  std::array<double, kMaxFaultParams> param{};
};

struct FaultSchedule {
  uint64_t seed = 1;
  std::vector<FaultSpec> faults;
};

const std::vector<FaultKindInfo>& faultCatalogue();
const FaultKindInfo& faultInfo(FaultKind kind);
const FaultKindInfo* findFaultKind(std::string_view name);
// "channel.loss, channel.burst_loss, ...", for messages and --help.
std::string faultKindNames();

// Checks one fault against the catalogue. An unknown kind is kUnimplemented (naming the
// known ones); an unknown or out-of-range parameter, or an impossible timing, is
// kInvalidArgument. Messages start with `where` (e.g. "faults[2]").
bool makeFaultSpec(const FaultSpecText& text, const std::string& where, FaultSpec& spec,
                   WireError& error);
bool makeFaultSchedule(const FaultScheduleText& text, FaultSchedule& schedule, WireError& error);

}  // namespace hil
