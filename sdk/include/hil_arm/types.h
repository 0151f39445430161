#pragma once
// hil-arm's drive SDK: what a drive interface says of itself in its handshake, and the
// fixed-size vocabulary of its cycle (hil-emulator and hil-bridge speak the same; so does
// every program of the project, which shares these types).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hil_arm {

//! The drive protocol this SDK speaks (docs/PROTOCOL.md).
inline constexpr uint32_t kProtocolVersion = 3;
//! Most joints an arm may have.
inline constexpr int kMaxJoints = 8;
//! Most sensors besides the encoders a feedback carries, and values per sensor (a pose:
//! x, y, z, qw, qx, qy, qz).
inline constexpr int kMaxSensors = 8;
inline constexpr int kMaxSensorValues = 7;

//! One value per joint, on the stack (at most kMaxJoints): the cycle never allocates.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;

//! How emulated time moves: with each command (lockstep) or on the server's clock.
enum class TimingMode { kLockstep, kRealtime };

//! What the drives take as a torque command: +-voltage_limit_v analog, linear in the
//! rated torque, or a digital torque in per mille of it (CiA 402's target torque).
enum class CommandInterface { kAnalogVoltage, kDigitalTorque };
inline constexpr int32_t kMaxTorquePermilleWord = 32767;  //!< the INT16 of a target torque

//! Who serves the drive channel.
enum class ServerKind { kUnspecified, kEmulator, kBridge };

//! Bits of a joint's status word (RobotState::status).
namespace status_bit {
inline constexpr uint32_t kEnabled = 1;
inline constexpr uint32_t kSaturated = 2;  //!< the command was clamped at the drive's limit
inline constexpr uint32_t kWatchdog = 4;   //!< torque removed: too many periods without a command
inline constexpr uint32_t kFault = 8;
inline constexpr uint32_t kBrake = 16;  //!< holding brake engaged
inline constexpr uint32_t kEstop = 32;  //!< emergency stop: torque off, brakes on
}  // namespace status_bit

//! Bits of the drive interface's latched fault word (RobotState::fault_word): they stay
//! until a fault reset after their cause is gone (Robot::resetFaults).
namespace fault_bit {
inline constexpr uint32_t kWatchdog = 1;
inline constexpr uint32_t kDriveFault = 2;
inline constexpr uint32_t kEstop = 4;
}  // namespace fault_bit

//! The newest sample of one sensor: its values in the order and units of its SensorInfo.
struct SensorSample {
  bool valid = false;          //!< false before the first sample, when occluded, out of range
  int64_t sample_time_ns = 0;  //!< the drive interface's clock when it was taken [ns]
  int value_count = 0;         //!< values used
  std::array<double, kMaxSensorValues> values{};
};

//! One joint's drive, as the handshake describes it.
struct JointInfo {
  std::string name;
  uint64_t encoder_counts_per_rev = 0;  //!< at the motor shaft [counts/rev]
  double gear_ratio = 1.0;              //!< motor revolutions per joint revolution
  //! Motor torque at +voltage_limit_v (analog) or at 1000 per mille (digital) [N m].
  double rated_torque_nm = 0.0;
  double voltage_limit_v = 10.0;     //!< analog: the full-scale command [V]
  uint32_t max_torque_permille = 0;  //!< digital: the drive's limit [per mille]

  //! The joint torque of a full-scale command: gear ratio x rated torque [N m].
  double fullScaleTorqueNm() const { return gear_ratio * rated_torque_nm; }
};

//! A sensor besides the motor encoders.
struct SensorInfo {
  std::string kind;                   //!< tracker, probe, accelerometer
  std::string name;                   //!< unique on the arm: t1, probe, tip
  std::string mounted_on;             //!< a URDF link, "flange", or "world"
  std::string frame;                  //!< the frame its values are in: "station", "sensor", ...
  double rate_hz = 0.0;               //!< samples per second (0: every period) [Hz]
  double latency_s = 0.0;             //!< from sampling to the feedback that carries it [s]
  std::vector<std::string> channels;  //!< one name per value
  std::vector<std::string> units;     //!< one unit per value
};

//! What a drive interface says of itself in its handshake.
struct RobotInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string robot_name;
  std::vector<JointInfo> joints;
  int64_t control_period_ns = 1'000'000;  //!< one cycle [ns]
  TimingMode timing_mode = TimingMode::kLockstep;
  uint32_t watchdog_periods = 0;    //!< periods without a valid command that trip the watchdog
  uint32_t fault_word = 0;          //!< faults latched at the handshake (fault_bit)
  std::vector<SensorInfo> sensors;  //!< what RobotState::sensors holds, in order
  CommandInterface command_interface = CommandInterface::kAnalogVoltage;
  ServerKind server_kind = ServerKind::kUnspecified;
  std::string drive_interface;  //!< what the drives are, for people

  int dof() const { return static_cast<int>(joints.size()); }
  double controlPeriodS() const { return static_cast<double>(control_period_ns) * 1e-9; }
  //! The index of the sensor named `name` in `sensors`, or -1.
  int sensorIndex(std::string_view name) const {
    for (size_t i = 0; i < sensors.size(); ++i) {
      if (sensors[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  //! The largest joint torque joint `i`'s drive takes [N m].
  double maxTorqueNm(int i) const {
    const JointInfo& j = joints[static_cast<size_t>(i)];
    return command_interface == CommandInterface::kDigitalTorque
               ? j.fullScaleTorqueNm() * j.max_torque_permille / 1000.0
               : j.fullScaleTorqueNm();
  }
};

}  // namespace hil_arm
