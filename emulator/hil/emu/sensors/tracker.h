#pragma once
// An optical tracking system (HTC Vive-like): tracker T1 on the flange and up to three
// trackers fixed to the worktable (T2-T4), all sampled together at the system's rate,
// reported in the base-station frame with Gaussian noise on each position, and delivered
// `latency` after they were taken. Sample times are on the emulator clock.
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
  int worktable_count = 0;
  std::array<Eigen::Vector3d, kMaxWorktableTrackers> worktable{};  // in the robot base frame
  uint64_t seed = 1;
};

class Tracker {
 public:
  explicit Tracker(const TrackerParams& p);
  void reset();
  // Called once per control period with the time and the true flange pose then.
  void update(int64_t time_ns, const Eigen::Vector3d& flange_pos,
              const Eigen::Quaterniond& flange_rot);
  // The newest samples whose latency has passed.
  const TrackerFrame& latest() const { return latest_.t1; }
  const TrackerFrame& latestWorktable(int i) const {
    return latest_.worktable[static_cast<size_t>(i)];
  }
  const TrackerParams& params() const { return p_; }

 private:
  static constexpr int kQueue = 64;
  struct SampleSet {
    TrackerFrame t1;
    std::array<TrackerFrame, kMaxWorktableTrackers> worktable{};
  };
  TrackerFrame measure(int64_t t, const Eigen::Vector3d& world, const Eigen::Matrix3d& rot);
  TrackerParams p_;
  Eigen::Isometry3d station_inv_;
  Rng rng_;
  int64_t next_sample_ns_ = 0;
  std::array<SampleSet, kQueue> pending_{};
  int head_ = 0, count_ = 0;
  SampleSet latest_;
};

}  // namespace hil::emu
