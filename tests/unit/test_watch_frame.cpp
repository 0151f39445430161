// What `hilctl watch` prints of a frame: the fault word's bits by name, the lease holder,
// the flange in mm, as a block for a terminal and as one line for a pipe.
#include <gtest/gtest.h>

#include "hilctl/watch_frame.h"

namespace hil::client {
namespace {

WatchFrame frame() {
  WatchFrame f;
  f.status.robot_name = "dobdpf";
  f.status.joint_count = 2;
  f.status.controller_connected = true;
  f.status.controller_name = "ctl-a";
  f.status.emulator_time_ns = 1'500'000'000;
  f.status.step = 1500;
  f.status.commands_applied = 1499;
  f.status.fault_word = fault_bit::kWatchdog | fault_bit::kEstop;
  TruthState t;
  t.link_position_rad = {0.0, M_PI / 2};
  t.flange_position_m = {0.5, -0.25, 0.125};
  f.truth = t;
  return f;
}

TEST(WatchFrame, TheFaultWordIsShownByTheNamesOfItsBits) {
  EXPECT_EQ(faultBitNames(0), "none");
  EXPECT_EQ(faultBitNames(fault_bit::kWatchdog | fault_bit::kEstop), "watchdog|e-stop");
  EXPECT_EQ(faultBitNames(fault_bit::kDriveFault | 0x100), "drive fault|0x100");
}

TEST(WatchFrame, ALineHasTheClockTheLeaseTheFaultsAndTheFlangeInMm) {
  const std::string line = watchLine(frame());
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find("t=1.500s step=1500"), std::string::npos) << line;
  EXPECT_NE(line.find("lease='ctl-a'"), std::string::npos) << line;
  EXPECT_NE(line.find("applied=1499"), std::string::npos) << line;
  EXPECT_NE(line.find("fault=0x5(watchdog|e-stop)"), std::string::npos) << line;
  EXPECT_NE(line.find("flange_mm=500.000,-250.000,125.000"), std::string::npos) << line;
  EXPECT_NE(line.find("joints_deg=0.000,90.000"), std::string::npos) << line;
}

TEST(WatchFrame, ABlockWithoutGroundTruthSaysSoAndAFreeLeaseIsFree) {
  WatchFrame f = frame();
  f.truth.reset();
  f.status.controller_connected = false;
  const std::string block = watchBlock(f);
  EXPECT_NE(block.find("lease       free"), std::string::npos) << block;
  EXPECT_NE(block.find("flange mm   -\n"), std::string::npos) << block;
  EXPECT_NE(block.find("fault word  0x00000005 (watchdog|e-stop)"), std::string::npos) << block;
}

TEST(WatchFrame, ARecordingThatTheDiskRefusedShowsAsFailedWithItsReason) {
  WatchFrame f = frame();
  EXPECT_NE(watchBlock(f).find("recording   off\n"), std::string::npos) << watchBlock(f);
  f.status.recording = true;
  f.status.recording_path = "/data/run.hilrec";
  EXPECT_NE(watchLine(f).find("recording=/data/run.hilrec"), std::string::npos) << watchLine(f);
  f.status.recording = false;
  f.status.recording_failed = true;
  f.status.recording_stop_reason = "write failed: No space left on device";
  EXPECT_NE(watchBlock(f).find("recording   FAILED: write failed: No space left on device\n"),
            std::string::npos)
      << watchBlock(f);
}

}  // namespace
}  // namespace hil::client
