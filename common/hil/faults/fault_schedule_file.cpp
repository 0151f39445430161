#include "hil/faults/fault_schedule_file.h"

#include <cmath>

namespace hil {

FaultScheduleText readFaultSchedule(const YamlReader& r) {
  r.onlyKeys({"seed", "faults"});
  FaultScheduleText s;
  s.seed = static_cast<uint64_t>(r.integer("seed", 0, INT64_MAX, 1));
  if (!r.has("faults")) return s;
  const auto list = r.list("faults");
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader& f = list[i];
    FaultSpecText t;
    t.kind = f.text("kind");
    if (f.has("at_s") && f.has("at_sequence")) {
      f.fail("at_sequence", "give at_s or at_sequence, not both");
    }
    t.at_time_ns = std::llround(f.number("at_s", 0.0, 1e6, 0.0) * 1e9);
    t.at_sequence = static_cast<uint64_t>(f.integer("at_sequence", 1, INT64_MAX, 0));
    t.duration_s = f.number("duration_s", 0.0, 1e6, 0.0);
    t.period_s = f.number("period_s", 0.0, 1e6, 0.0);
    for (const auto& kv : f.node()) {
      const std::string key = kv.first.as<std::string>();
      if (key == "kind" || key == "at_s" || key == "at_sequence" || key == "duration_s" ||
          key == "period_s") {
        continue;
      }
      t.parameters[key] = f.number(key, -1e12, 1e12);
    }
    std::string where = f.keyPath("kind");  // "faults[i]"
    where.resize(where.size() - 5);
    FaultSpec checked;
    WireError e;
    if (!makeFaultSpec(t, where, checked, e)) throw ConfigError(f.file(), "", e.message);
    s.faults.push_back(std::move(t));
  }
  if (s.faults.size() > kMaxFaults) {
    r.fail("faults", "at most " + std::to_string(kMaxFaults) + " faults in one schedule");
  }
  return s;
}

FaultScheduleText loadFaultSchedule(const std::string& path) {
  return readFaultSchedule(YamlReader::load(path));
}

}  // namespace hil
