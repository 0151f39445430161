#pragma once
// The sensor faults between the measurement and the feedback frame: encoders (stuck,
// jumps, missed counts), tracker samples (occluded, stale, extra noise, a moved base
// station) and accelerometers (offset, drift, stuck). Each acts on the samples of its
// kind by number (the k-th tracker sample, the k-th accelerometer), as the fault
// catalogue names them. Fixed-size; nothing here allocates once built.
#include <array>
#include <cstdint>
#include <vector>

#include "hil/emu/faults/fault_injector.h"
#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::emu {

class SensorFaultStage {
 public:
  // Where the trackers' and the accelerometers' samples are in the feedback frame.
  SensorFaultStage(const std::vector<int>& tracker_samples, const std::vector<int>& accel_samples);
  int trackers() const { return tracker_count_; }
  int accelerometers() const { return accel_count_; }
  void reset();
  // `noise` draws the extra tracker noise (one standard normal per call).
  void apply(const FaultEffects& fx, FaultInjector& noise, DriveFeedbackFrame& f);
  void visitState(StateArchive& a) {
    a(count_offset_), a(last_true_count_), a(missed_fraction_acc_), a(held_), a(holding_);
    a(noise_sample_time_), a(noise_offset_);
  }

 private:
  void encoders(const FaultEffects& fx, DriveFeedbackFrame& f);
  void trackerSamples(const FaultEffects& fx, FaultInjector& noise, DriveFeedbackFrame& f);
  void accelSamples(const FaultEffects& fx, DriveFeedbackFrame& f);

  std::array<int, kMaxSensors> tracker_index_{}, accel_index_{};
  int tracker_count_ = 0, accel_count_ = 0;
  // What an encoder reports differs from the true count by this.
  std::array<int64_t, kMaxJoints> count_offset_{};
  std::array<int64_t, kMaxJoints> last_true_count_{};
  std::array<double, kMaxJoints> missed_fraction_acc_{};
  // A stale tracker or stuck accelerometer repeats this sample; extra noise per sample.
  std::array<SensorSample, kMaxSensors> held_{};
  std::array<bool, kMaxSensors> holding_{};
  std::array<int64_t, kMaxSensors> noise_sample_time_{};
  std::array<std::array<double, 3>, kMaxSensors> noise_offset_{};
};

}  // namespace hil::emu
