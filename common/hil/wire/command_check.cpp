#include "hil/wire/command_check.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace hil {
namespace {

std::string joint(int i) {
  return "joint " + std::to_string(i + 1);
}

bool checkVoltages(const DriveCommandFrame& c, double range_v, WireError& error) {
  for (int i = 0; i < c.joint_count; ++i) {
    const double v = c.voltage[static_cast<size_t>(i)];
    if (!std::isfinite(v)) {
      error = {ErrorCode::kNotFinite, "voltage of " + joint(i) + " is not finite"};
      return false;
    }
    if (std::abs(v) > range_v) {
      error = {ErrorCode::kOutOfRange, "voltage of " + joint(i) + " is " + std::to_string(v) +
                                           " V, outside +-" + std::to_string(range_v) + " V"};
      return false;
    }
  }
  return true;
}

bool checkTorques(const DriveCommandFrame& c, WireError& error) {
  for (int i = 0; i < c.joint_count; ++i) {
    const int32_t t = c.torque_permille[static_cast<size_t>(i)];
    if (t > kMaxTorquePermilleWord || t < -kMaxTorquePermilleWord) {
      error = {ErrorCode::kOutOfRange, "torque of " + joint(i) + " is " + std::to_string(t) +
                                           " per mille, outside the INT16 target torque (+-" +
                                           std::to_string(kMaxTorquePermilleWord) + ")"};
      return false;
    }
  }
  return true;
}

}  // namespace

bool checkCommand(const DriveCommandFrame& c, const CommandLimits& limits, uint64_t last_sequence,
                  WireError& error) {
  if (c.joint_count != limits.joint_count) {
    error = {ErrorCode::kWrongJointCount, "command has " + std::to_string(c.joint_count) +
                                              " values, the robot has " +
                                              std::to_string(limits.joint_count) + " joints"};
    return false;
  }
  if (c.interface != limits.interface) {
    error = {ErrorCode::kInvalidArgument,
             limits.interface == CommandInterface::kDigitalTorque
                 ? "these drives take a digital torque (torque_permille), not volts"
                 : "these drives take volts (voltage), not a digital torque"};
    return false;
  }
  const bool values_ok = c.interface == CommandInterface::kDigitalTorque
                             ? checkTorques(c, error)
                             : checkVoltages(c, limits.range_v, error);
  if (!values_ok) return false;
  if (c.sequence <= last_sequence) {
    error = {ErrorCode::kStaleSequence, "sequence " + std::to_string(c.sequence) +
                                            " is not newer than " + std::to_string(last_sequence)};
    return false;
  }
  return true;
}

}  // namespace hil
