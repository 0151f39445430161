#pragma once
// An optical tracker (HTC Vive-like) on the flange: samples the pose of tracker T1 at
// its own rate, reports it in the base-station frame with Gaussian noise, and delivers
// each sample `latency` after it was taken. Sample times are on the emulator clock.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "hil/util/rng.h"
#include "hil/wire/frames.h"

namespace hil::emu {

struct TrackerParams {
  bool enabled = true;
  int64_t period_ns = 4'000'000;  // 250 Hz
  int64_t latency_ns = 4'000'000;
  double noise_m = 1e-4;  // standard deviation per axis
  Eigen::Vector3d t1_in_flange = Eigen::Vector3d::Zero();
  Eigen::Isometry3d base_station = Eigen::Isometry3d::Identity();  // station pose in robot base
  uint64_t seed = 1;
};

class Tracker {
 public:
  explicit Tracker(const TrackerParams& p);
  void reset();
  // Called once per control period with the time and the true flange pose then.
  void update(int64_t time_ns, const Eigen::Vector3d& flange_pos,
              const Eigen::Quaterniond& flange_rot);
  // The newest sample whose latency has passed.
  const TrackerFrame& latest() const { return latest_; }
  const TrackerParams& params() const { return p_; }

 private:
  static constexpr int kQueue = 64;
  TrackerParams p_;
  Eigen::Isometry3d station_inv_;
  Rng rng_;
  int64_t next_sample_ns_ = 0;
  std::array<TrackerFrame, kQueue> pending_{};
  int head_ = 0, count_ = 0;
  TrackerFrame latest_;
};

}  // namespace hil::emu
