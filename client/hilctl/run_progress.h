#pragma once
// The progress of one controller run on stderr, always (with --json too: stdout is the
// JSON's): "case n of N, controller: p % of the path, t s left". On a terminal one line
// redrawn in place a few times a second; otherwise one line at every quarter.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace hil::client {

// Which case of an experiment a run is.
struct RunLabel {
  int index = 0;  // 1-based; 0: not one of a numbered series
  int count = 0;
  std::string controller;
};

// The text of one update: the label, the percentage of the path and, once there is
// a rate to judge by, the time left.
std::string progressText(const RunLabel& label, double fraction, std::optional<double> left_s);

// The program's cycles from a hil-controller log ("program of N cycles"), if it is there.
std::optional<uint64_t> programCycles(const std::string& controller_log);

class RunProgress {
 public:
  using Clock = std::chrono::steady_clock;
  RunProgress(RunLabel label, std::FILE* out, bool redraw);
  // `done` of `total` cycles at `now`; prints when an update is due.
  void update(uint64_t done, uint64_t total, Clock::time_point now);
  // The last update's line ended (a terminal's line is left standing).
  void finish();

 private:
  RunLabel label_;
  std::FILE* out_;
  bool redraw_;
  std::optional<Clock::time_point> first_;  // the first update with a cycle done
  uint64_t first_done_ = 0;
  Clock::time_point last_print_{};
  int quarter_ = -1;  // without redraw: the last quarter printed
  bool drawn_ = false;
};

}  // namespace hil::client
