// The convert layer round-trips frames and reports bad bytes instead of guessing.
#include <gtest/gtest.h>

#include "hil/v3/drive.pb.h"
#include "hil/wire/command_check.h"
#include "hil/wire/drive_codec.h"

namespace hil {
namespace {

TEST(DriveCodec, CommandAndFeedbackRoundTrip) {
  DriveCodec emulator, controller;
  DriveCommandFrame c;
  c.sequence = 42;
  c.controller_time_ns = 123456789;
  c.enable = true;
  c.joint_count = 5;
  c.voltage = {1.5, -2.25, 0.0, 9.99, -10.0};
  const auto bytes = controller.encodeCommand(c);
  DriveCommandFrame out;
  HelloInfo hello;
  WireError e;
  ASSERT_EQ(emulator.decodeControllerMessage(bytes.data(), bytes.size(), out, hello, e),
            ControllerMessageKind::kCommand);
  EXPECT_EQ(out.sequence, 42u);
  EXPECT_EQ(out.joint_count, 5);
  EXPECT_EQ(out.voltage, c.voltage);

  DriveFeedbackFrame f;
  f.sequence = 42;
  f.drive_time_ns = 5'000'000;
  f.joint_count = 5;
  f.encoder_counts = {1, -2, 1LL << 40, 0, -7};
  f.status = {1, 3, 16, 0, 4};
  f.sensor_count = 3;  // a pose, a gap, a 2-axis acceleration
  f.sensors[0] = {true, 4'000'000, 7, {0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0}};
  f.sensors[1] = {false, 5'000'000, 1, {-3e-5}};
  f.sensors[2] = {true, 5'000'000, 2, {0.25, -9.81}};
  const auto fb_bytes = emulator.encodeFeedback(f);
  DriveFeedbackFrame f2;
  HandshakeInfo hs;
  ASSERT_EQ(controller.decodeEmulatorMessage(fb_bytes.data(), fb_bytes.size(), f2, hs, e),
            EmulatorMessageKind::kFeedback);
  EXPECT_EQ(f2.encoder_counts, f.encoder_counts);
  EXPECT_EQ(f2.status, f.status);
  ASSERT_EQ(f2.sensor_count, 3);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(f2.sensors[i].valid, f.sensors[i].valid) << i;
    EXPECT_EQ(f2.sensors[i].sample_time_ns, f.sensors[i].sample_time_ns) << i;
    EXPECT_EQ(f2.sensors[i].value_count, f.sensors[i].value_count) << i;
    EXPECT_EQ(f2.sensors[i].values, f.sensors[i].values) << i;
  }
}

// A digital drive's command (CiA 402 target torques) and its handshake; a command with
// both kinds of value, or the wrong kind, or beyond an INT16, is refused with the reason.
TEST(DriveCodec, DigitalTorqueCommandsRoundTripAndAreCheckedAgainstTheDrives) {
  DriveCodec emulator, controller;
  DriveCommandFrame c;
  c.sequence = 3;
  c.joint_count = 2;
  c.interface = CommandInterface::kDigitalTorque;
  c.torque_permille = {-2500, 731};
  auto bytes = controller.encodeCommand(c);
  DriveCommandFrame out;
  HelloInfo hello;
  WireError e;
  ASSERT_EQ(emulator.decodeControllerMessage(bytes.data(), bytes.size(), out, hello, e),
            ControllerMessageKind::kCommand);
  EXPECT_EQ(out.interface, CommandInterface::kDigitalTorque);
  EXPECT_EQ(out.torque_permille, c.torque_permille);
  const CommandLimits digital{2, CommandInterface::kDigitalTorque, 12.0};
  EXPECT_TRUE(checkCommand(out, digital, 0, e)) << e.message;
  const CommandLimits analog{2, CommandInterface::kAnalogVoltage, 12.0};
  EXPECT_FALSE(checkCommand(out, analog, 0, e));
  EXPECT_EQ(e.code, ErrorCode::kInvalidArgument);
  EXPECT_NE(e.message.find("take volts"), std::string::npos) << e.message;
  out.torque_permille[1] = 40000;
  EXPECT_FALSE(checkCommand(out, digital, 0, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);

  v3::ControllerMessage both;
  both.mutable_command()->add_voltage(1.0);
  both.mutable_command()->add_torque_permille(10);
  const std::string b = both.SerializeAsString();
  EXPECT_EQ(emulator.decodeControllerMessage(reinterpret_cast<const uint8_t*>(b.data()), b.size(),
                                             out, hello, e),
            ControllerMessageKind::kInvalid);
  EXPECT_EQ(e.code, ErrorCode::kInvalidArgument);

  HandshakeInfo h;
  h.command_interface = CommandInterface::kDigitalTorque;
  h.joints.push_back({"j1", 8192, 100.0, 0.08, 10.0, 2500});
  bytes = emulator.encodeHandshake(h);
  DriveFeedbackFrame f;
  HandshakeInfo h2;
  ASSERT_EQ(controller.decodeEmulatorMessage(bytes.data(), bytes.size(), f, h2, e),
            EmulatorMessageKind::kHandshake);
  EXPECT_EQ(h2.command_interface, CommandInterface::kDigitalTorque);
  EXPECT_EQ(h2.joints[0].max_torque_permille, 2500u);
}

TEST(DriveCodec, TheHandshakeDescribesTheSensorsInTheirOrder) {
  DriveCodec emulator, controller;
  HandshakeInfo h;
  h.robot_name = "arm";
  h.joints.push_back({"j1", 4096, 50.0, 1.2, 10.0});
  h.fault_word = fault_bit::kWatchdog;
  h.sensors.push_back({"tracker",
                       "t1",
                       "flange",
                       "station",
                       250.0,
                       0.004,
                       {"x", "y", "z", "qw", "qx", "qy", "qz"},
                       {"m", "m", "m", "1", "1", "1", "1"}});
  h.sensors.push_back(
      {"accelerometer", "tip", "link2", "sensor", 100.0, 0.0, {"x", "z"}, {"m/s^2", "m/s^2"}});
  const auto bytes = emulator.encodeHandshake(h);
  HandshakeInfo out;
  DriveFeedbackFrame f;
  WireError e;
  ASSERT_EQ(controller.decodeEmulatorMessage(bytes.data(), bytes.size(), f, out, e),
            EmulatorMessageKind::kHandshake);
  EXPECT_EQ(out.protocol_version, 3u);
  EXPECT_EQ(out.fault_word, fault_bit::kWatchdog);
  ASSERT_EQ(out.sensors.size(), 2u);
  EXPECT_EQ(out.sensors[1].kind, "accelerometer");
  EXPECT_EQ(out.sensors[1].name, "tip");
  EXPECT_EQ(out.sensors[1].mounted_on, "link2");
  EXPECT_EQ(out.sensors[1].rate_hz, 100.0);
  EXPECT_EQ(out.sensors[0].latency_s, 0.004);
  EXPECT_EQ(out.sensors[1].channels, (std::vector<std::string>{"x", "z"}));
  EXPECT_EQ(out.sensors[0].units.size(), 7u);
}

TEST(DriveCodec, AFeedbackFrameWithMoreSensorsThanItHoldsIsRefused) {
  v3::EmulatorMessage m;
  for (int i = 0; i <= kMaxSensors; ++i) m.mutable_feedback()->add_sensors()->set_valid(true);
  const std::string bytes = m.SerializeAsString();
  DriveCodec codec;
  DriveFeedbackFrame f;
  HandshakeInfo h;
  WireError e;
  EXPECT_EQ(codec.decodeEmulatorMessage(bytes.data(), bytes.size(), f, h, e),
            EmulatorMessageKind::kInvalid);
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
}

TEST(DriveCodec, GarbageAndEmptyMessagesAreTypedErrors) {
  DriveCodec codec;
  DriveCommandFrame c;
  HelloInfo h;
  WireError e;
  const uint8_t garbage[] = {0xff, 0xff, 0xff, 0x01, 0x02};
  EXPECT_EQ(codec.decodeControllerMessage(garbage, sizeof garbage, c, h, e),
            ControllerMessageKind::kInvalid);
  EXPECT_EQ(e.code, ErrorCode::kMalformed);
  EXPECT_EQ(codec.decodeControllerMessage(garbage, 0, c, h, e), ControllerMessageKind::kInvalid);
  EXPECT_EQ(e.code, ErrorCode::kUnknownMessage);
}

}  // namespace
}  // namespace hil
