#include "hil/emu/sensors/sensor_factory.h"

#include "hil/emu/sensors/accelerometer.h"
#include "hil/emu/sensors/displacement_probe.h"
#include "hil/emu/sensors/tracker.h"

namespace hil::emu {
namespace {

struct SensorKind {
  const char* name;
  SensorBuilder (*read)(const YamlReader& entry, const RobotDescription& robot);
};

SensorBuilder tracker(const YamlReader& e, const RobotDescription&) {
  return readTracker(e);
}
SensorBuilder probe(const YamlReader& e, const RobotDescription&) {
  return readProbe(e);
}

// One line per kind.
constexpr SensorKind kKinds[] = {
    {"tracker", tracker},
    {"probe", probe},
    {"accelerometer", readAccelerometer},
};

}  // namespace

std::string sensorKindNames() {
  std::string out;
  for (const SensorKind& k : kKinds) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

SensorBuilder readSensor(const YamlReader& entry, const RobotDescription& robot) {
  const std::string kind = entry.text("kind");
  for (const SensorKind& k : kKinds) {
    if (kind == k.name) return k.read(entry, robot);
  }
  entry.fail("kind", "unknown sensor kind '" + kind + "' (known: " + sensorKindNames() + ")");
}

}  // namespace hil::emu
