#pragma once
#include <stdexcept>
#include <string>

namespace hil {

// A setup error in a configuration file: the message names the file and the key.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

}  // namespace hil
