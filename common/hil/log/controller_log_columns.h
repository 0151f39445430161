#pragma once
// The columns of hil-controller's per-cycle CSV log, named once for its writer and its
// readers (hilctl's experiments). Every column that has a unit ends in it, spelled as in
// the config keys (rad, v, nm, m, m_s2, ns): time_ns, sequence, segment; q_ref1_rad..,
// q_motor1_rad.., the command in the drives' unit (voltage1_v.. or torque1_permille..),
// tau_cmd1_nm.. (joint side); x_ref_m, y_ref_m, z_ref_m; then per sensor in the
// handshake's order NAME_valid, NAME_time_ns and NAME_CHANNEL_UNIT for each of its values
// (units from the handshake; a dimensionless value has none); last the law's own
// signals, law_NAME_UNIT. Columns without a unit are counts, indices or 0/1 flags.
#include <array>
#include <cctype>
#include <string>

namespace hil::log {

// The suffix a unit adds to a column name: "m/s^2" -> "_m_s2", "N m" -> "_nm", "1" -> "".
inline std::string unitSuffix(const std::string& unit) {
  std::string s;
  for (const char c : unit) {
    if (c == '/') s.push_back('_');
    if (std::isalnum(static_cast<unsigned char>(c)))
      s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return s.empty() || s == "1" ? "" : "_" + s;
}

struct JointQuantity {
  const char* name;
  const char* unit;
};

inline constexpr std::array<const char*, 3> kCycleColumns{"time_ns", "sequence", "segment"};
inline constexpr JointQuantity kJointReference{"q_ref", "rad"};
inline constexpr JointQuantity kJointMeasured{"q_motor", "rad"};
inline constexpr JointQuantity kJointTorque{"tau_cmd", "N m"};
inline JointQuantity commandQuantity(bool digital_torque) {
  return digital_torque ? JointQuantity{"torque", "permille"} : JointQuantity{"voltage", "V"};
}
inline constexpr std::array<const char*, 3> kCartesianColumns{"x_ref_m", "y_ref_m", "z_ref_m"};

// "q_motor3_rad" for the third joint (`joint` 0-based).
inline std::string jointColumn(const JointQuantity& q, int joint) {
  return q.name + std::to_string(joint + 1) + unitSuffix(q.unit);
}
// "t1_x_m", "t1_valid", "probe_time_ns".
inline std::string sensorColumn(const std::string& sensor, const std::string& channel,
                                const std::string& unit = "") {
  return sensor + "_" + channel + unitSuffix(unit);
}

// "law_d_hat1_nm".
inline std::string lawColumn(const std::string& signal, const std::string& unit) {
  return "law_" + signal + unitSuffix(unit);
}

}  // namespace hil::log
