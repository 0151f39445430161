#include "hil/emu/sensors/tracker.h"

#include <stdexcept>

namespace hil::emu {

Tracker::Tracker(const TrackerParams& p) : p_(p), station_inv_(p.base_station.inverse()) {
  if (p_.period_ns <= 0) throw std::invalid_argument("tracker period must be > 0");
  if (p_.latency_ns < 0 || p_.latency_ns / p_.period_ns + 2 > kQueue) {
    throw std::invalid_argument("tracker latency must be within 62 sample periods");
  }
  if (p_.worktable_count < 0 || p_.worktable_count > kMaxWorktableTrackers) {
    throw std::invalid_argument("at most 3 worktable trackers");
  }
  reset();
}

void Tracker::reset() {
  rng_.reseed(p_.seed);
  next_sample_ns_ = 0;
  head_ = count_ = 0;
  latest_ = SampleSet{};
}

TrackerFrame Tracker::measure(int64_t t, const Eigen::Vector3d& world, const Eigen::Matrix3d& rot) {
  Eigen::Vector3d meas = station_inv_ * world;
  for (int i = 0; i < 3; ++i) meas[i] += p_.noise_m * rng_.normal();
  const Eigen::Quaterniond q(station_inv_.linear() * rot);
  TrackerFrame f;
  f.valid = true;
  f.sample_time_ns = t;
  f.position_m = {meas.x(), meas.y(), meas.z()};
  f.orientation_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return f;
}

void Tracker::update(int64_t t, const Eigen::Vector3d& flange_pos,
                     const Eigen::Quaterniond& flange_rot) {
  if (!p_.enabled) return;
  if (t >= next_sample_ns_ && count_ < kQueue) {
    SampleSet& s = pending_[static_cast<size_t>((head_ + count_) % kQueue)];
    const Eigen::Matrix3d r = flange_rot.toRotationMatrix();
    s.t1 = measure(t, flange_pos + r * p_.t1_in_flange, r);
    // The worktable trackers sit with their axes along the robot base's.
    for (int i = 0; i < p_.worktable_count; ++i) {
      s.worktable[static_cast<size_t>(i)] =
          measure(t, p_.worktable[static_cast<size_t>(i)], Eigen::Matrix3d::Identity());
    }
    ++count_;
    next_sample_ns_ += p_.period_ns;
    if (next_sample_ns_ <= t) next_sample_ns_ = t + p_.period_ns;
  }
  while (count_ > 0) {
    const SampleSet& s = pending_[static_cast<size_t>(head_)];
    if (s.t1.sample_time_ns + p_.latency_ns > t) break;
    latest_ = s;
    head_ = (head_ + 1) % kQueue;
    --count_;
  }
}

}  // namespace hil::emu
