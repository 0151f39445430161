// The emulator core's parts on their own: the drive network (DriveNetwork), the
// watchdog and the latched faults (DriveWatchdog, FaultLatch), the sensor faults
// (SensorFaultStage) and the sensor latency (FeedbackDelayLine).
#include <gtest/gtest.h>

#include "hil/drive/drive_watchdog.h"
#include "hil/drive/fault_latch.h"
#include "hil/emu/drives/drive_network.h"
#include "hil/emu/faults/sensor_fault_stage.h"
#include "hil/emu/sensors/feedback_delay_line.h"

namespace hil::emu {
namespace {

using drive::DriveWatchdog;
using drive::FaultLatch;
using drive::WatchdogReaction;

DriveCommandFrame command(uint64_t sequence, bool reset = false) {
  DriveCommandFrame c;
  c.sequence = sequence;
  c.joint_count = 1;
  c.voltage[0] = static_cast<double>(sequence);
  c.fault_reset = reset;
  return c;
}

TEST(DriveNetwork, CommandsArriveInOrderLateHeldBackTwiceOrNever) {
  DriveNetwork ch;
  ch.send(command(1), 0, {});
  DriveNetwork::Delivery d = ch.deliver(0);
  ASSERT_NE(d.newest, nullptr);
  EXPECT_EQ(d.newest->sequence, 1u);
  ch.send(command(2), 1, {false, 2, false, false});  // two periods late
  EXPECT_EQ(ch.deliver(1).newest, nullptr);
  EXPECT_EQ(ch.deliver(2).newest, nullptr);
  ch.send(command(3), 3, {false, 0, true, false});  // held back behind the next
  ch.send(command(4), 3, {});
  d = ch.deliver(3);
  ASSERT_NE(d.newest, nullptr);
  EXPECT_EQ(d.newest->sequence, 4u) << "the late 2 came first, then 4; 3 behind it is stale";
  EXPECT_EQ(d.delivered, 2);
  EXPECT_EQ(ch.stale(), 1u);
  ch.send(command(5, true), 4, {false, 0, false, true});  // duplicated
  d = ch.deliver(4);
  EXPECT_EQ(d.delivered, 1);
  EXPECT_TRUE(d.fault_reset);
  EXPECT_EQ(ch.stale(), 2u) << "the copy carries a sequence the drives have";
  ch.send(command(6), 5, {true, 0, false, false});
  EXPECT_EQ(ch.deliver(5).newest, nullptr);
  EXPECT_EQ(ch.lost(), 1u);
  for (uint64_t k = 0; k < DriveNetwork::kDepth + 3; ++k) {
    ch.send(command(10 + k), 6, {false, 10, false, false});
  }
  EXPECT_EQ(ch.lost(), 4u) << "more in flight than the channel holds";
}

TEST(FaultLatch, AResetClearsOnlyWhatNoLongerHasACause) {
  FaultLatch l;
  l.tripWatchdog();
  l.latchDriveFault(2);
  l.latchEstop();
  EXPECT_EQ(l.word(), fault_bit::kWatchdog | fault_bit::kDriveFault | fault_bit::kEstop);
  std::array<bool, kMaxJoints> active{};
  active[2] = true;
  l.reset(active, true);  // the drive fault and the e-stop are still there
  EXPECT_EQ(l.word(), fault_bit::kDriveFault | fault_bit::kEstop);
  l.reset({}, false);
  EXPECT_EQ(l.word(), 0u);
  l.latchEstop();
  l.powerUp();
  EXPECT_EQ(l.word(), 0u);
}

TEST(DriveWatchdog, TripsAtItsLimitOnlyWithTheDrivesOnAndHoldLastKeepsTheTripsOutput) {
  FaultLatch latch;
  DriveWatchdog w(3, WatchdogReaction::kHoldLast, 0.1);
  for (int k = 0; k < 10; ++k) w.missed(false, k, command(1), latch);
  EXPECT_FALSE(latch.watchdog()) << "drives off: nothing to watch";
  w.fresh();
  w.missed(true, 100, command(7), latch);
  w.missed(true, 101, command(7), latch);
  EXPECT_FALSE(latch.watchdog());
  w.missed(true, 102, command(7), latch);
  ASSERT_TRUE(latch.watchdog());
  EXPECT_TRUE(w.takeTrip());
  EXPECT_FALSE(w.takeTrip()) << "the trip is an event, once";
  EXPECT_TRUE(w.holding());
  EXPECT_EQ(w.following(command(8), true).sequence, 7u) << "not what arrives after the trip";
  w.restart();  // a new session: drives off, the latch stays
  EXPECT_FALSE(w.holding());
  EXPECT_TRUE(latch.watchdog());
  w.onFaultReset(latch);
  latch.reset({}, false);
  EXPECT_FALSE(latch.watchdog());
  EXPECT_EQ(w.following(command(9), latch.watchdog()).sequence, 9u);

  DriveWatchdog q(1, WatchdogReaction::kQuickStop, 0.1);
  FaultLatch l2;
  q.missed(true, 1'000'000'000, command(1), l2);
  EXPECT_TRUE(q.quickStopping(true, 1'050'000'000));
  EXPECT_FALSE(q.quickStopping(true, 1'100'000'000)) << "over after quick_stop_s";
}

TEST(SensorFaultStage, TrackersAccelerometersAndEncodersEachByNumber) {
  SensorFaultStage stage({1}, {0});  // sample 0 an accelerometer, sample 1 a tracker
  FaultInjector noise;
  DriveFeedbackFrame f;
  f.joint_count = 1;
  f.sensor_count = 2;
  f.sensors[0] = {true, 10, 2, {1.0, 2.0}};
  f.sensors[1] = {true, 10, 7, {0.1, 0.2, 0.3, 1, 0, 0, 0}};
  FaultEffects fx;
  fx.accel_offset[0] = {0.5, -0.5, 0.0};
  fx.tracker_offset_m = {0.01, 0.0, 0.0};
  fx.encoder_jump[0] = 100;
  f.encoder_counts[0] = 7;
  stage.apply(fx, noise, f);
  EXPECT_DOUBLE_EQ(f.sensors[0].values[0], 1.5);
  EXPECT_DOUBLE_EQ(f.sensors[0].values[1], 1.5);
  EXPECT_DOUBLE_EQ(f.sensors[1].values[0], 0.11);
  EXPECT_EQ(f.encoder_counts[0], 107);
  // Stuck: the sample of the onset repeats; stale: the tracker's.
  FaultEffects stuck;
  stuck.accel_stuck[0] = true;
  stuck.tracker_stale[0] = true;
  DriveFeedbackFrame g = f;
  g.sensors[0] = {true, 20, 2, {3.0, 4.0}};
  g.sensors[1] = {true, 20, 7, {0.5, 0.5, 0.5, 1, 0, 0, 0}};
  stage.apply(stuck, noise, g);
  const DriveFeedbackFrame first = g;
  g.sensors[0] = {true, 30, 2, {5.0, 6.0}};
  g.sensors[1] = {true, 30, 7, {0.9, 0.9, 0.9, 1, 0, 0, 0}};
  stage.apply(stuck, noise, g);
  EXPECT_EQ(g.sensors[0].values, first.sensors[0].values);
  EXPECT_EQ(g.sensors[0].sample_time_ns, 20);
  EXPECT_EQ(g.sensors[1].values, first.sensors[1].values);
  g.sensors[0] = {true, 40, 2, {7.0, 8.0}};
  stage.apply(FaultEffects{}, noise, g);
  EXPECT_DOUBLE_EQ(g.sensors[0].values[0], 7.0) << "released after the window";
}

TEST(FeedbackDelayLine, AFrameIsDelayedByWholePeriodsAndNeverOvertaken) {
  FeedbackDelayLine line;
  DriveFeedbackFrame f;
  std::vector<uint64_t> sent;
  const int delays[] = {0, 0, 2, 2, 2, 0, 5, 1, 0};
  for (uint64_t k = 0; k < 9; ++k) {
    f.sequence = k;
    sent.push_back(line.push(f, delays[k]).sequence);
  }
  EXPECT_EQ(sent, (std::vector<uint64_t>{0, 1, 1, 1, 2, 5, 5, 6, 8}));
  line.restart();
  f.sequence = 100;
  EXPECT_EQ(line.push(f, 3).sequence, 100u) << "nothing of an earlier session";
}

}  // namespace
}  // namespace hil::emu
