#include "hil/util/config_error.h"

namespace hil {

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& what)
    : std::runtime_error(file + ": " + (key.empty() ? std::string() : key + ": ") + what),
      file_(file),
      key_(key) {}

}  // namespace hil
