#pragma once
// A model the plant cannot step stably or build at all. It names the config key it comes
// from as data, so that the emulator's config error points at it without reading the
// message (the message says what and why, for a person).
#include <stdexcept>
#include <string>

namespace hil::emu {

class PlantModelError : public std::invalid_argument {
 public:
  // `joint` 0-based, or -1 for the arm as a whole; `key` the joint's config key
  // (stiffness_nm_per_rad, ...) or, for the arm, the config section (robot, timing).
  PlantModelError(int joint, std::string key, const std::string& what)
      : std::invalid_argument(what), joint_(joint), key_(std::move(key)) {}
  int joint() const { return joint_; }
  const std::string& key() const { return key_; }
  // Where in an emulator config: joints[N].KEY for a joint, else the section.
  std::string configKey() const {
    return joint_ < 0 ? key_ : "joints[" + std::to_string(joint_) + "]." + key_;
  }

 private:
  int joint_;
  std::string key_;
};

}  // namespace hil::emu
