#pragma once
// The run's summary (JSON): cycles, saturation, the law's own figures, how far the
// feedback trailed, and the time windows of the program's tagged segments (what the
// experiments evaluate). A stopped run has fewer cycles than planned and only the
// windows it completed.
#include <string>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/run/cycle_log.h"
#include "hil/ctl/run/supervisor.h"
#include "hil/ctl/run/window_clock.h"
#include "hil/ctl/trajectory/path_program.h"

namespace hil::ctl {

struct RunFigures {
  uint64_t saturated = 0;
  LawReport law;
  LagFigures lag;
};

// The summary as one line of JSON. `log`: how many cycles ran; `clock`: when they passed
// the plan's windows.
std::string summaryJson(const Plan& plan, const CycleLog& log, const WindowClock& clock,
                        const RunFigures& figures);
// Writes `json` to `path`; throws std::runtime_error naming the file and the error (a full
// disk shows at the write or at the close), and leaves no partial file behind.
void writeSummary(const std::string& path, const std::string& json);

}  // namespace hil::ctl
