#pragma once
// Plain, fixed-size drive-channel frames: what the physics and control cores see.
// The protobuf types of proto/hil/v3 stay behind drive_codec.h.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil_arm/types.h"

namespace hil {

// The vocabulary of the drive channel is the SDK's (hil_arm/types.h): what its handshake
// and feedback carry, shared by every program of the project.
using hil_arm::kMaxJoints;
using hil_arm::kMaxSensors;
using hil_arm::kMaxSensorValues;
using hil_arm::kMaxTorquePermilleWord;
// 3: every ZeroMQ message begins with its channel's header frame (channel_header.h); 2:
// sensors as a list, described in the handshake (version 1 named them: T1-T4, probe).
using hil_arm::CommandInterface;
using hil_arm::kProtocolVersion;
using hil_arm::ServerKind;
using hil_arm::TimingMode;
namespace status_bit = hil_arm::status_bit;
namespace fault_bit = hil_arm::fault_bit;
using SensorSample = hil_arm::SensorSample;
using SensorInfo = hil_arm::SensorInfo;
using JointDriveInfo = hil_arm::JointInfo;
using HandshakeInfo = hil_arm::RobotInfo;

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

struct DriveFeedbackFrame {
  uint64_t sequence = 0;
  // The drive interface's clock at the period's end: the plant's time on the emulator,
  // periods x period on a bridge (the wire's DriveFeedback.emulator_time_ns).
  int64_t drive_time_ns = 0;
  int joint_count = 0;
  std::array<int64_t, kMaxJoints> encoder_counts{};
  std::array<uint32_t, kMaxJoints> status{};
  int sensor_count = 0;  // in the handshake's order
  std::array<SensorSample, kMaxSensors> sensors{};
  uint32_t fault_word = 0;  // fault_bit
};

struct HelloInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string client_name;
};

}  // namespace hil
