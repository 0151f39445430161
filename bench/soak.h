#pragma once
// The soak (issue 20): a daemon, a controller holding a pose program after program,
// three telemetry observers, a recording with rotation, a repeating fault schedule and
// session clients polling status, for hours of emulated time in lockstep at full speed
// and for minutes in realtime at 1 kHz; every process's memory, descriptors and threads
// sampled at intervals.
#include <string>

namespace hil::bench {

struct SoakOptions {
  double lockstep_hours = 1.0;  // emulated
  double realtime_min = 10.0;   // wall clock (= emulated)
  double program_s = 3600.0;    // one controller run's hold (streamed: no planning time)
  double sample_s = 10.0;       // wall clock between samples
  double max_part_mb = 32.0;    // the recording's parts
};

// The markdown section for RESULTS.md (also the command and the targets met).
std::string soak(const SoakOptions& options);
// A telemetry observer that runs until SIGTERM, then prints "frames lost".
int runSoakObserver(const std::string& endpoint);
// A session client polling status `hz` times a second until SIGTERM.
int runStatusPoller(const std::string& endpoint, double hz);

}  // namespace hil::bench
