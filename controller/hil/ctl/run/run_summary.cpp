#include "hil/ctl/run/run_summary.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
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

std::string summaryJson(const Plan& plan, const CycleLog& log, const WindowClock& clock,
                        const RunFigures& f) {
  std::ostringstream out;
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
  out << "]}";
  return out.str();
}

void writeSummary(const std::string& path, const std::string& json) {
  const std::string text = json + "\n";
  std::FILE* f = std::fopen(path.c_str(), "we");
  int error = f == nullptr ? errno : 0;
  if (f != nullptr) {
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) error = errno;
    if (std::fclose(f) != 0 && error == 0) error = errno;
    if (error != 0) (void)std::remove(path.c_str());
  }
  if (error != 0) {
    throw std::runtime_error("cannot write summary " + path + ": " + std::strerror(error));
  }
}

}  // namespace hil::ctl
