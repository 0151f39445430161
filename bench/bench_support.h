#pragma once
// What the benchmarks share: timing and percentiles, a daemon of their own, and a
// controller loop that times every exchange.
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "hil/util/child_process.h"

namespace hil::bench {

using Clock = std::chrono::steady_clock;
inline const std::string kSrc = HIL_SOURCE_DIR;

inline double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

struct Percentiles {
  double p50, p90, p99, max;
};
Percentiles percentiles(std::vector<double> v);
int64_t monotonicNs();

struct LoopFigures {
  double cycles_per_s;
  Percentiles rtt_us;
};

struct Daemon {
  ChildProcess process;
  std::string drive, session;
};
// A daemon on `drive` and `session`, up and answering; `extra` replaces the default
// telemetry endpoint when given.
Daemon startDaemon(const std::string& drive, const std::string& session, const std::string& timing,
                   const std::vector<std::string>& extra = {});
long peakRssKb(int pid);   // VmHWM
long residentKb(int pid);  // VmRSS

// A controller of its own: the real drive client and semi-closed loop holding the
// pose it finds, timing every exchange. With `realtime`, from a command to the first
// feedback that echoes it.
struct ClosedLoop {
  LoopFigures figures;
  size_t request_bytes = 0, reply_bytes = 0;
};
ClosedLoop closedLoop(const std::string& drive_endpoint, int n, bool realtime);

}  // namespace hil::bench
