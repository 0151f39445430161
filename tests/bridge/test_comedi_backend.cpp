// The Comedi back end against the fake of comedilib's C API: the exact calls it makes to
// set the board up (subdevices, channels, ranges, calibration, counter mode), to run a
// period, and the order of the safe-state writes (0 V, enable off, brake on).
#include <comedilib.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bridge_test_support.h"
#include "fake_comedi.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/bridge/io/comedi_backend.h"

namespace hil::bridge::test {
namespace {

using Calls = std::vector<std::string>;

class ComediBackendTest : public ::testing::Test {
 protected:
  void SetUp() override { resetFakeComedi(); }
  BridgeConfig config_ = fakeConfig("example.yaml");
};

std::string mode(bool index) {
  unsigned m =
      NI_GPCT_COUNTING_MODE_QUADRATURE_X4_BITS | NI_GPCT_COUNTING_DIRECTION_HW_UP_DOWN_BITS;
  if (index) m |= NI_GPCT_INDEX_ENABLE_BIT | NI_GPCT_INDEX_PHASE_HIGH_A_HIGH_B_BITS;
  return std::to_string(m);
}

TEST_F(ComediBackendTest, SetsUpEachJointsChannelsWithTheRangeTheCounterModeAndTheLineDirections) {
  config_.joints[1].index = true;
  ComediBackend io(config_);
  const FakeComedi& b = fakeComedi();
  EXPECT_EQ(b.calls.front(), "comedi_open(/dev/comedi0)");
  EXPECT_EQ(io.describe(), "comedi /dev/comedi0 (fake_6259)");
  const Calls ranges = b.only("comedi_find_range");
  ASSERT_EQ(ranges.size(), 5u);
  EXPECT_EQ(ranges[2], "comedi_find_range(1,2,0,-10.000000,10.000000)") << "UNIT_volt, ±range_v";
  // No calibration file on this board: the hardware converter, from volts.
  EXPECT_TRUE(b.only("comedi_parse_calibration_file").empty());
  EXPECT_EQ(b.only("comedi_get_hardcal_converter")[0],
            "comedi_get_hardcal_converter(1,0,0," + std::to_string(COMEDI_FROM_PHYSICAL) + ")");
  const Calls modes = b.only("comedi_set_counter_mode");
  ASSERT_EQ(modes.size(), 5u);
  EXPECT_EQ(modes[0], "comedi_set_counter_mode(11,0," + mode(false) + ")");
  EXPECT_EQ(modes[1], "comedi_set_counter_mode(11,1," + mode(true) + ")") << "index reset";
  EXPECT_EQ(b.only("comedi_arm_channel")[4],
            "comedi_arm_channel(11,4," + std::to_string(NI_GPCT_ARM_IMMEDIATE) + ")");
  const Calls dio = b.only("comedi_dio_config");
  ASSERT_EQ(dio.size(), 11u);  // enable and brake per joint, then the e-stop
  EXPECT_EQ(dio[0], "comedi_dio_config(2,0," + std::to_string(COMEDI_OUTPUT) + ")");
  EXPECT_EQ(dio[1], "comedi_dio_config(2,8," + std::to_string(COMEDI_OUTPUT) + ")");
  EXPECT_EQ(dio[10], "comedi_dio_config(2,15," + std::to_string(COMEDI_INPUT) + ")");
}

TEST_F(ComediBackendTest, TheSafeStateWritesZeroVoltsThenEnablesOffThenBrakesOnInThatOrder) {
  ComediBackend io(config_);
  fakeComedi().clear();
  HardwareDrive drive(config_, io);  // its constructor writes the safe state
  Calls expected;
  for (int j = 0; j < 5; ++j)
    expected.push_back("comedi_data_write(1," + std::to_string(j) + ",0,0,32768)");
  for (int j = 0; j < 5; ++j) expected.push_back("comedi_dio_write(2," + std::to_string(j) + ",0)");
  for (int j = 0; j < 5; ++j)
    expected.push_back("comedi_dio_write(2," + std::to_string(8 + j) + ",0)");
  // Then the first read, for the handshake's first feedback.
  for (int j = 0; j < 5; ++j)
    expected.push_back("comedi_data_read(11," + std::to_string(j) + ",0,0)");
  expected.push_back("comedi_dio_read(2,15)");
  EXPECT_EQ(fakeComedi().calls, expected) << "mid-scale code = 0 V; release lines off = brakes on";
}

TEST_F(ComediBackendTest, APeriodReadsEveryCounterAndTheEstopThenWritesTheCalibratedVoltages) {
  fakeComedi().calibration_file = true;
  ComediBackend io(config_);
  EXPECT_EQ(fakeComedi().only("comedi_get_softcal_converter").size(), 5u);
  HardwareDrive drive(config_, io);
  fakeComedi().clear();
  fakeComedi().estop_bit = 1;  // the chain closed: not pressed (active low)
  DriveCommandFrame c = command(1, 5, true, 1.0);
  c.voltage[3] = -2.0;
  drive.accept(c);
  const DriveFeedbackFrame& f = drive.advance();
  EXPECT_EQ(f.fault_word, 0u);
  const Calls& calls = fakeComedi().calls;
  ASSERT_EQ(calls.size(), 6u + 5u + 5u + 5u);
  for (int j = 0; j < 5; ++j)
    EXPECT_EQ(calls[j], "comedi_data_read(11," + std::to_string(j) + ",0,0)");
  EXPECT_EQ(calls[5], "comedi_dio_read(2,15)");
  EXPECT_EQ(calls[6], "comedi_dio_write(2,0,1)") << "enable first";
  EXPECT_EQ(calls[11], "comedi_dio_write(2,8,1)") << "then the brakes released";
  // 1 V: 32767.5 + 12 (the calibration file's zero) + 3276.75.
  EXPECT_EQ(calls[16], "comedi_data_write(1,0,0,0,36056)");
  EXPECT_EQ(calls[19], "comedi_data_write(1,3,0,0,26226)");
}

TEST_F(ComediBackendTest,
       CountsAreWidenedAcrossTheCounterWrapSignedByDirectionAndAnOpenChainIsPressed) {
  config_.joints[2].direction = -1;
  fakeComedi().counter_value = {{0, 0xfffffff0u}, {2, 100}};
  ComediBackend io(config_);
  fakeComedi().counter_value = {{0, 0x10u}, {2, 40}};
  fakeComedi().estop_bit = 0;
  IoInputs in;
  ASSERT_TRUE(io.readInputs(in));
  EXPECT_EQ(in.counts[0], 0x20) << "across the 32-bit wrap";
  EXPECT_EQ(in.counts[2], 60) << "counting down is the joint's positive sense";
  EXPECT_TRUE(in.estop_pressed);
}

// The joint angle the controller computes from the counts (hil-controller's
// jointAngles: q = counts / CPR * 2 pi / N), for the paper checks below.
double jointAngle(const BridgeJoint& j, int64_t counts) {
  return static_cast<double>(counts) / static_cast<double>(j.counts_per_rev) * 2.0 * M_PI /
         j.gear_ratio;
}

TEST_F(ComediBackendTest, ZeroCountsMakeTheCounterReadingAtTheZeroPoseTheJointsZeroInItsSense) {
  // example.yaml: 1048576 counts per motor revolution, gear ratio 100, so a quarter of a
  // joint revolution is 26214400 counts.
  const int64_t quarter = 1048576LL * 100 / 4;
  config_.joints[0].zero_counts = 5000;
  config_.joints[1].zero_counts = -7000;  // the zero pose lies below the power-up pose
  config_.joints[1].direction = -1;
  config_.joints[3].zero_counts = 0;
  // At the bridge's start the counters read: joint 1 at its zero, joint 2 a quarter turn
  // in its positive sense (the counter counts down: 2^32 - k reads as -k), joint 4 where
  // it powered up; joint 3 has no zero_counts: its start pose is the zero.
  fakeComedi().counter_value = {
      {0, 5000u}, {1, static_cast<uint32_t>(-7000 - quarter)}, {2, 123456u}, {3, 0u}};
  ComediBackend io(config_);
  IoInputs in;
  ASSERT_TRUE(io.readInputs(in));
  EXPECT_EQ(in.counts[0], 0);
  EXPECT_DOUBLE_EQ(jointAngle(config_.joints[1], in.counts[1]), M_PI / 2);
  EXPECT_EQ(in.counter[1], -7000 - quarter) << "read as signed";
  EXPECT_EQ(in.counts[2], 0) << "without zero_counts the start pose is the zero";
  EXPECT_EQ(in.counter[2], 123456) << "what --check tells the operator to put in zero_counts";
  // Joint 1 turns back a quarter (across the counter's wrap below 0); joint 4 a quarter
  // the negative way from its zero, joint 3 moves 10 counts.
  fakeComedi().counter_value = {{0, static_cast<uint32_t>(5000 - quarter)},
                                {1, static_cast<uint32_t>(-7000)},
                                {2, 123466u},
                                {3, static_cast<uint32_t>(-quarter)}};
  ASSERT_TRUE(io.readInputs(in));
  EXPECT_DOUBLE_EQ(jointAngle(config_.joints[0], in.counts[0]), -M_PI / 2);
  EXPECT_EQ(in.counts[1], 0);
  EXPECT_EQ(in.counts[2], 10);
  EXPECT_DOUBLE_EQ(jointAngle(config_.joints[3], in.counts[3]), -M_PI / 2);
}

TEST_F(ComediBackendTest, AFailedWriteLatchesADriveFaultAndGoesToTheSafeStateInThatPeriod) {
  ComediBackend io(config_);
  HardwareDrive drive(config_, io);
  fakeComedi().fail_data_write_channel = 3;
  fakeComedi().clear();
  drive.accept(command(1, 5, true, 1.0));
  const DriveFeedbackFrame& f = drive.advance();
  EXPECT_TRUE(f.fault_word & fault_bit::kDriveFault);
  EXPECT_FALSE(drive.enabled());
  const Calls writes = fakeComedi().only("comedi_dio_write");
  ASSERT_EQ(writes.size(), 20u) << "enable, release, then the safe state's enable off and brake on";
  EXPECT_EQ(writes[10], "comedi_dio_write(2,0,0)");
  EXPECT_EQ(writes[19], "comedi_dio_write(2,12,0)");
  EXPECT_STREQ(io.lastError(), "analog write on subdevice 1 channel 3: fake error");
}

TEST_F(ComediBackendTest, AMissingDeviceOrAWrongSubdeviceIsRefusedNamingIt) {
  fakeComedi().fail_open = true;
  try {
    ComediBackend io(config_);
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot open the Comedi device /dev/comedi0: No such device");
  }
  resetFakeComedi();
  config_.joints[0].encoder.subdevice = 1;
  try {
    ComediBackend io(config_);
    FAIL() << "accepted an analog output as a counter";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "/dev/comedi0 subdevice 1 channel 0: not a counter subdevice (encoder of joint1)");
  }
  EXPECT_EQ(fakeComedi().calls.back(), "comedi_close()");
}

}  // namespace
}  // namespace hil::bridge::test
