#include "hil/wire/command_check.h"

#include <cmath>
#include <string>

namespace hil {

bool checkCommand(const DriveCommandFrame& c, int joint_count, double range_v,
                  uint64_t last_sequence, WireError& error) {
  if (c.joint_count != joint_count) {
    error = {ErrorCode::kWrongJointCount, "command has " + std::to_string(c.joint_count) +
                                              " voltages, the robot has " +
                                              std::to_string(joint_count) + " joints"};
    return false;
  }
  for (int i = 0; i < c.joint_count; ++i) {
    const double v = c.voltage[static_cast<size_t>(i)];
    if (!std::isfinite(v)) {
      error = {ErrorCode::kNotFinite,
               "voltage of joint " + std::to_string(i + 1) + " is not finite"};
      return false;
    }
    if (std::abs(v) > range_v) {
      error = {ErrorCode::kOutOfRange, "voltage of joint " + std::to_string(i + 1) + " is " +
                                           std::to_string(v) + " V, outside +-" +
                                           std::to_string(range_v) + " V"};
      return false;
    }
  }
  if (c.sequence <= last_sequence) {
    error = {ErrorCode::kStaleSequence, "sequence " + std::to_string(c.sequence) +
                                            " is not newer than " + std::to_string(last_sequence)};
    return false;
  }
  return true;
}

}  // namespace hil
