#pragma once
// The control laws a controller config may name (`law:`), each with the top-level config
// keys it reads besides the common ones.
#include <string>
#include <vector>

#include "hil/ctl/control/control_law.h"
#include "hil/robot/robot_description.h"
#include "hil/util/yaml_reader.h"

namespace hil::ctl {

struct LawKind {
  const char* name;
  std::vector<std::string> keys;
  LawBuilder (*read)(const YamlReader& root, const RobotDescription& robot);
};

// The law named `name` (ConfigError on `law` naming the known ones if there is none).
const LawKind& findLaw(const YamlReader& root, const std::string& name);
// Whether some law reads top-level key `key` (a block of its own: dob, tracker, ...).
bool someLawReads(const std::string& key);
std::string lawNames();

}  // namespace hil::ctl
