#include "hil/bridge/channel_check.h"

#include <cstdlib>

#include "hil/drive/loop_clock.h"

namespace hil::bridge {
namespace {

// The counter's reading is what to put in `zero_counts` with the joint at its zero pose.
void printJoint(std::FILE* out, const BridgeJoint& j, int64_t first, int64_t last,
                int64_t counter) {
  std::fprintf(out,
               "  %-10s analog out %d/%d at 0 V (range +-%.1f V, limit %.1f V); encoder %d/%d: "
               "%lld counts, moved %lld over the check, counter reads %lld (zero_counts: %s); "
               "enable %d/%d off (active %s); brake release %d/%d off (active %s)\n",
               j.name.c_str(), j.analog_out.subdevice, j.analog_out.channel, j.output_range_v,
               j.voltage_limit_v, j.encoder.subdevice, j.encoder.channel,
               static_cast<long long>(last), static_cast<long long>(std::llabs(last - first)),
               static_cast<long long>(counter),
               j.zero_counts ? std::to_string(*j.zero_counts).c_str() : "none, the start pose",
               j.enable.at.subdevice, j.enable.at.channel, j.enable.active_high ? "high" : "low",
               j.brake_release.at.subdevice, j.brake_release.at.channel,
               j.brake_release.active_high ? "high" : "low");
}

}  // namespace

int checkChannels(const BridgeConfig& config, IoBackend& io, int periods, std::FILE* out) {
  std::fprintf(out, "hil-bridge --check: %s, %zu joints (%s)\n", io.describe().c_str(),
               config.joints.size(), config.file.c_str());
  if (!writeSafeState(io)) {
    std::fprintf(out, "  FAILED to write the safe state: %s\n", io.lastError());
    return 1;
  }
  IoInputs first, in;
  bool ok = io.readInputs(first);
  in = first;
  int64_t deadline = drive::monotonicNs();
  for (int p = 1; ok && p < periods; ++p) {
    deadline += config.control_period_ns;
    drive::sleepUntil(deadline);
    ok = io.readInputs(in);
  }
  if (!ok) {
    std::fprintf(out, "  FAILED to read the inputs: %s\n", io.lastError());
    return 1;
  }
  for (size_t k = 0; k < config.joints.size(); ++k) {
    printJoint(out, config.joints[k], first.counts[k], in.counts[k], in.counter[k]);
  }
  std::fprintf(out, "  e-stop %d/%d: %s\n", config.estop.at.subdevice, config.estop.at.channel,
               in.estop_pressed ? "PRESSED (chain open): close it before enabling" : "closed");
  std::fprintf(out, "hil-bridge --check: outputs left safe (0 V, enable off, brakes on)\n");
  return in.estop_pressed ? 1 : 0;
}

}  // namespace hil::bridge
