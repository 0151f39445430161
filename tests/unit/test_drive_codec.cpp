// The convert layer round-trips frames and reports bad bytes instead of guessing.
#include <gtest/gtest.h>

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
  f.emulator_time_ns = 5'000'000;
  f.joint_count = 5;
  f.encoder_counts = {1, -2, 1LL << 40, 0, -7};
  f.status = {1, 3, 16, 0, 4};
  f.tracker.valid = true;
  f.tracker.sample_time_ns = 4'000'000;
  f.tracker.position_m = {0.1, 0.2, 0.3};
  f.worktable_count = 3;
  for (int i = 0; i < 3; ++i) {
    f.worktable[static_cast<size_t>(i)].valid = true;
    f.worktable[static_cast<size_t>(i)].position_m = {1.0 + i, 2.0, -0.5 * i};
  }
  const auto fb_bytes = emulator.encodeFeedback(f);
  DriveFeedbackFrame f2;
  HandshakeInfo hs;
  ASSERT_EQ(controller.decodeEmulatorMessage(fb_bytes.data(), fb_bytes.size(), f2, hs, e),
            EmulatorMessageKind::kFeedback);
  EXPECT_EQ(f2.encoder_counts, f.encoder_counts);
  EXPECT_EQ(f2.status, f.status);
  EXPECT_EQ(f2.tracker.position_m, f.tracker.position_m);
  EXPECT_TRUE(f2.tracker.valid);
  ASSERT_EQ(f2.worktable_count, 3);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(f2.worktable[i].position_m, f.worktable[i].position_m);
    EXPECT_TRUE(f2.worktable[i].valid);
  }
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
