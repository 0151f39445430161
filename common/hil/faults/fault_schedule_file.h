#pragma once
// A fault schedule in YAML, as hil-emulator --faults, the emulator config's `faults:`
// key and hilctl faults read it:
//
//   seed: 7
//   faults:
//     - kind: channel.loss      # see faultKindNames()
//       at_s: 1.0               # emulated time since the reset, or
//       # at_sequence: 500      # the arrival of this command
//       duration_s: 0.05        # 0 or absent: one period
//       period_s: 0.5           # repeats (absent: once)
//       probability: 1.0        # the kind's parameters, by name
//
// Errors name the file and the key; the catalogue checks the kinds and parameters.
#include <string>

#include "hil/faults/fault_catalogue.h"
#include "hil/util/yaml_reader.h"

namespace hil {

FaultScheduleText loadFaultSchedule(const std::string& path);
// The same from a mapping inside another file.
FaultScheduleText readFaultSchedule(const YamlReader& node);

}  // namespace hil
