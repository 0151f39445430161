#pragma once
// The columns of hil-controller's per-cycle CSV log, named once for its writer and its
// readers (hilctl's experiments): time_ns, sequence, segment; q_ref1..n, q_motor1..n,
// the command in the drives' unit (voltage1..n or torque_permille1..n), tau_cmd1..n
// (joint side, N m); x_ref, y_ref, z_ref; then per sensor in the handshake's order
// NAME_valid, NAME_time_ns and NAME_CHANNEL for each of its values; last the law's own
// signals, law_NAME (an observer's estimate, the tool position it computes).
#include <array>
#include <string>

namespace hil::log {

inline constexpr std::array<const char*, 3> kCycleColumns{"time_ns", "sequence", "segment"};
inline constexpr std::array<const char*, 2> kJointReferenceAndMeasured{"q_ref", "q_motor"};
inline constexpr const char* kJointTorque = "tau_cmd";
inline const char* commandQuantity(bool digital_torque) {
  return digital_torque ? "torque_permille" : "voltage";
}
inline constexpr std::array<const char*, 3> kCartesianColumns{"x_ref", "y_ref", "z_ref"};

// "q_motor3" for the third joint (`joint` 0-based).
inline std::string jointColumn(const char* quantity, int joint) {
  return quantity + std::to_string(joint + 1);
}
// "t1_x", "t1_valid", "probe_time_ns".
inline std::string sensorColumn(const std::string& sensor, const std::string& channel) {
  return sensor + "_" + channel;
}

// "law_d_hat1".
inline std::string lawColumn(const std::string& signal) {
  return "law_" + signal;
}

}  // namespace hil::log
