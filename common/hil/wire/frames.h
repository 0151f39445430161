#pragma once
// Plain, fixed-size drive-channel frames: what the physics and control cores see.
// The protobuf types of proto/hil/v3 stay behind drive_codec.h.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hil {

inline constexpr int kMaxJoints = 8;
// Sensor samples in one feedback frame besides the encoders, and values per sample (a
// pose: x, y, z, qw, qx, qy, qz).
inline constexpr int kMaxSensors = 8;
inline constexpr int kMaxSensorValues = 7;
// 3: every ZeroMQ message begins with its channel's header frame (channel_header.h); 2:
// sensors as a list, described in the handshake (version 1 named them: T1-T4, probe).
inline constexpr uint32_t kProtocolVersion = 3;

enum class TimingMode { kLockstep, kRealtime };

// What the drives take as a torque command (mirror hil.v3.CommandInterface): volts, or a
// digital torque in per mille of the rated torque (CiA 402's target torque).
enum class CommandInterface { kAnalogVoltage, kDigitalTorque };
inline constexpr int32_t kMaxTorquePermilleWord = 32767;  // the INT16 of a target torque

// Per-joint status word bits (mirror hil.v3.DriveStatusBit).
namespace status_bit {
inline constexpr uint32_t kEnabled = 1;
inline constexpr uint32_t kSaturated = 2;
inline constexpr uint32_t kWatchdog = 4;
inline constexpr uint32_t kFault = 8;
inline constexpr uint32_t kBrake = 16;
inline constexpr uint32_t kEstop = 32;
}  // namespace status_bit

// Latched faults of the drive interface (mirror hil.v3.FaultWordBit).
namespace fault_bit {
inline constexpr uint32_t kWatchdog = 1;
inline constexpr uint32_t kDriveFault = 2;
inline constexpr uint32_t kEstop = 4;
}  // namespace fault_bit

struct DriveCommandFrame {
  uint64_t sequence = 0;
  int64_t controller_time_ns = 0;
  bool enable = false;
  bool fault_reset = false;  // clears latched faults whose cause is gone
  int joint_count = 0;
  CommandInterface interface = CommandInterface::kAnalogVoltage;  // which array is filled
  std::array<double, kMaxJoints> voltage{};
  std::array<int32_t, kMaxJoints> torque_permille{};

  // The joint's command in its interface's unit (V or per mille).
  double setpoint(size_t joint) const {
    return interface == CommandInterface::kAnalogVoltage
               ? voltage[joint]
               : static_cast<double>(torque_permille[joint]);
  }
};

// The newest sample of one sensor, its values in the order and units the handshake's
// SensorInfo gives (MuJoCo's sensordata: a kind and an address in one array).
struct SensorSample {
  bool valid = false;          // false before the first sample, when occluded, out of range
  int64_t sample_time_ns = 0;  // emulator time at which it was taken
  int value_count = 0;
  std::array<double, kMaxSensorValues> values{};
};

struct DriveFeedbackFrame {
  uint64_t sequence = 0;
  int64_t emulator_time_ns = 0;
  int joint_count = 0;
  std::array<int64_t, kMaxJoints> encoder_counts{};
  std::array<uint32_t, kMaxJoints> status{};
  int sensor_count = 0;  // in the handshake's order
  std::array<SensorSample, kMaxSensors> sensors{};
  uint32_t fault_word = 0;  // fault_bit
};

// What the handshake says of a sensor.
struct SensorInfo {
  std::string kind;                   // tracker, probe, accelerometer
  std::string name;                   // unique in the scenario: t1, probe, tip
  std::string mounted_on;             // a URDF link, "flange", or "world"
  std::string frame;                  // the frame its values are in: "station", "sensor", ...
  double rate_hz = 0.0;               // samples per second (0: every period)
  std::vector<std::string> channels;  // one name per value
  std::vector<std::string> units;     // one unit per value
};

struct HelloInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string client_name;
};

struct JointDriveInfo {
  std::string name;
  uint64_t encoder_counts_per_rev = 0;
  double gear_ratio = 1.0;
  double rated_torque_nm = 0.0;  // at +voltage_limit_v (analog) or 1000 per mille (digital)
  double voltage_limit_v = 10.0;
  uint32_t max_torque_permille = 0;  // digital: the drive's limit
};

// Who serves the drive channel (mirror hil.v3.ServerKind).
enum class ServerKind { kUnspecified, kEmulator, kBridge };

struct HandshakeInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string robot_name;
  std::vector<JointDriveInfo> joints;
  int64_t control_period_ns = 1'000'000;
  TimingMode timing_mode = TimingMode::kLockstep;
  uint32_t watchdog_periods = 0;
  uint32_t fault_word = 0;          // fault_bit latched now: a new controller must reset them
  std::vector<SensorInfo> sensors;  // what DriveFeedbackFrame::sensors holds, in order
  CommandInterface command_interface = CommandInterface::kAnalogVoltage;
  ServerKind server_kind = ServerKind::kUnspecified;
  std::string drive_interface;  // what the drives are, for people ("comedi /dev/comedi0 (...)")
};

}  // namespace hil
