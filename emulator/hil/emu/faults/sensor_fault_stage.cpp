#include "hil/emu/faults/sensor_fault_stage.h"

#include <cmath>
#include <stdexcept>

namespace hil::emu {

SensorFaultStage::SensorFaultStage(const std::vector<int>& trackers, const std::vector<int>& accels)
    : tracker_count_(static_cast<int>(trackers.size())),
      accel_count_(static_cast<int>(accels.size())) {
  if (trackers.size() + accels.size() > static_cast<size_t>(kMaxSensors)) {
    throw std::invalid_argument("more sensor samples than a feedback frame holds");
  }
  for (size_t k = 0; k < trackers.size(); ++k) tracker_index_[k] = trackers[k];
  for (size_t k = 0; k < accels.size(); ++k) accel_index_[k] = accels[k];
  reset();
}

void SensorFaultStage::reset() {
  count_offset_.fill(0);
  missed_fraction_acc_.fill(0.0);
  holding_.fill(false);
  noise_sample_time_.fill(-1);
}

void SensorFaultStage::apply(const FaultEffects& fx, FaultInjector& noise, DriveFeedbackFrame& f) {
  encoders(fx, f);
  trackerSamples(fx, noise, f);
  accelSamples(fx, f);
}

void SensorFaultStage::encoders(const FaultEffects& fx, DriveFeedbackFrame& fb) {
  for (int i = 0; i < fb.joint_count; ++i) {
    const auto k = static_cast<size_t>(i);
    const int64_t truth = fb.encoder_counts[k];
    const int64_t step = truth - last_true_count_[k];
    last_true_count_[k] = truth;
    count_offset_[k] += fx.encoder_jump[k];
    if (fx.encoder_stuck[k]) {
      count_offset_[k] -= step;  // the reported count stays where it was
    } else if (fx.encoder_missed_fraction[k] > 0.0) {
      // A share of the increments never reaches the counter (a dirty disk, a noisy line).
      missed_fraction_acc_[k] += fx.encoder_missed_fraction[k] * static_cast<double>(step);
      const double whole = std::trunc(missed_fraction_acc_[k]);
      count_offset_[k] -= static_cast<int64_t>(whole);
      missed_fraction_acc_[k] -= whole;
    }
    fb.encoder_counts[k] = truth + count_offset_[k];
  }
}

void SensorFaultStage::trackerSamples(const FaultEffects& fx, FaultInjector& noise,
                                      DriveFeedbackFrame& fb) {
  for (int t = 0; t < tracker_count_; ++t) {
    const auto u = static_cast<size_t>(t);
    const auto at = static_cast<size_t>(tracker_index_[u]);
    SensorSample& s = fb.sensors[at];
    if (fx.tracker_stale[u]) {
      if (!holding_[at]) held_[at] = s;
      holding_[at] = true;
      s = held_[at];
      continue;
    }
    holding_[at] = false;
    if (fx.tracker_occluded[u]) s.valid = false;
    if (!s.valid) continue;
    if (fx.tracker_noise_m > 0.0) {
      if (noise_sample_time_[u] != s.sample_time_ns) {  // one draw per sample, not per period
        noise_sample_time_[u] = s.sample_time_ns;
        for (auto& o : noise_offset_[u]) o = fx.tracker_noise_m * noise.normal();
      }
      for (size_t a = 0; a < 3; ++a) s.values[a] += noise_offset_[u][a];
    }
    for (size_t a = 0; a < 3; ++a) s.values[a] += fx.tracker_offset_m[a];
  }
}

void SensorFaultStage::accelSamples(const FaultEffects& fx, DriveFeedbackFrame& fb) {
  for (int k = 0; k < accel_count_; ++k) {
    const auto u = static_cast<size_t>(k);
    const auto at = static_cast<size_t>(accel_index_[u]);
    SensorSample& s = fb.sensors[at];
    if (fx.accel_stuck[u]) {
      if (!holding_[at]) held_[at] = s;
      holding_[at] = true;
      s = held_[at];
      continue;
    }
    holding_[at] = false;
    if (!s.valid) continue;
    for (int a = 0; a < s.value_count && a < 3; ++a) {
      s.values[static_cast<size_t>(a)] += fx.accel_offset[u][static_cast<size_t>(a)];
    }
  }
}

}  // namespace hil::emu
