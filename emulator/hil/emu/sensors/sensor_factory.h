#pragma once
// The sensor kinds a scenario may list, by the `kind:` of their config entry.
#include <string>
#include <vector>

#include "hil/emu/sensors/sensor.h"
#include "hil/robot/robot_description.h"
#include "hil/util/yaml_reader.h"

namespace hil::emu {

// Reads one `sensors:` entry for `robot`; a ConfigError names the file and key if it is
// wrong.
SensorBuilder readSensor(const YamlReader& entry, const RobotDescription& robot);
// "tracker, probe, accelerometer": for messages.
std::string sensorKindNames();

}  // namespace hil::emu
