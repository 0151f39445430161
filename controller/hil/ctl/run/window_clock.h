#pragma once
// When the run passed its tagged windows: the emulated time of each window's first and
// last cycle (the feedback the cycle's log row records), taken as the cycles go, so that
// the summary needs no row of the log.
#include <cstdint>
#include <utility>
#include <vector>

#include "hil/ctl/trajectory/path_program.h"

namespace hil::ctl {

class WindowClock {
 public:
  // Room for every window is made here: passed() does not allocate.
  explicit WindowClock(const std::vector<PlannedWindow>& windows)
      : windows_(windows), times_(windows.size(), {0, 0}) {}
  // Cycle k begins with feedback of emulated time `time_ns`. Windows lie in program
  // order and do not overlap.
  void passed(size_t k, int64_t time_ns) {
    if (next_ == windows_.size()) return;
    const PlannedWindow& w = windows_[next_];
    if (k == w.first_sample) times_[next_].first = time_ns;
    if (k == w.last_sample) times_[next_++].second = time_ns;
  }
  // Window i's first and last cycle's times.
  const std::pair<int64_t, int64_t>& times(size_t i) const { return times_[i]; }

 private:
  const std::vector<PlannedWindow>& windows_;
  std::vector<std::pair<int64_t, int64_t>> times_;
  size_t next_ = 0;
};

}  // namespace hil::ctl
