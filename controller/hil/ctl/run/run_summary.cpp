#include "hil/ctl/run/run_summary.h"

#include <fstream>
#include <stdexcept>
#include <utility>

namespace hil::ctl {
namespace {

const char* typeName(Segment::Type t) {
  switch (t) {
    case Segment::Type::kCircle:
      return "circle";
    case Segment::Type::kLinear:
      return "linear";
    case Segment::Type::kCosine:
      return "cosine";
    case Segment::Type::kQuintic:
      return "quintic";
    case Segment::Type::kDwell:
      break;
  }
  return "dwell";
}

}  // namespace

void writeSummary(const std::string& path, const Plan& plan, const CycleLog& log,
                  const WindowClock& clock, const RunFigures& f) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write summary " + path);
  out.precision(12);
  out << "{\"cycles\":" << log.size() << ",\"planned_cycles\":" << plan.cycles
      << ",\"saturated_cycles\":" << f.saturated;
  for (const auto& [name, value] : f.law) out << ",\"" << name << "\":" << value;
  out << ",\"feedback_lag_periods\":{\"mean\":" << f.lag.mean() << ",\"max\":" << f.lag.max
      << "},\"windows\":[";
  const char* sep = "";
  for (size_t i = 0; i < plan.windows.size(); ++i) {
    const PlannedWindow& win = plan.windows[i];
    if (win.last_sample >= log.size()) break;  // a stopped run: the windows it completed
    const Segment& s = plan.program.segments[static_cast<size_t>(win.segment)];
    out << std::exchange(sep, ",") << "{\"tag\":\"" << win.tag << "\",\"segment\":" << win.segment
        << ",\"t_start_ns\":" << clock.times(i).first << ",\"t_end_ns\":" << clock.times(i).second
        << ",\"type\":\"" << typeName(s.type) << "\",\"center_m\":[" << s.center.x() << ','
        << s.center.y() << ',' << s.center.z() << "],\"radius_m\":" << s.radius << '}';
  }
  out << "]}\n";
}

}  // namespace hil::ctl
