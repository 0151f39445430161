// The sensor faults on their own: trackers, accelerometers and encoders, each by number.
#include <gtest/gtest.h>

#include "hil/emu/faults/sensor_fault_stage.h"

namespace hil::emu {
namespace {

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

}  // namespace
}  // namespace hil::emu
