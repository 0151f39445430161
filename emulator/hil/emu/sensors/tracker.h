#pragma once
// An optical tracking system (HTC Vive-like): one base station sampling its trackers
// together at the system's rate, reporting each pose in the base-station frame with
// Gaussian noise on the position, delivered `latency` after it was taken. Trackers sit
// on the flange (T1 of the DOB-DPF paper's Fig. 8) or fixed in the world (T2-T4 on the
// worktable). Sample times are on the emulator clock.
// Beyond white noise, each optional (0 is off): the sample set is taken at its stamp plus
// a Gaussian jitter (the sweeps' timing), the flange pose then extrapolated from the last
// two control periods; the position noise grows with the distance d from the station,
//   sigma = noise_m (d / noise_reference_distance_m)^2 per axis
// (a sweep measures angles, so an angle's noise is a position error growing as d, and
// the light a photodiode receives falls with d, so the angle's noise grows too: faster
// than linear, modelled as the square); and a fixed warp of the field (field_distortion.h).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/emu/sensors/field_distortion.h"
#include "hil/emu/sensors/sensor.h"
#include "hil/util/rng.h"
#include "hil/util/yaml_reader.h"
#include "hil/wire/sensor_views.h"

namespace hil::emu {

struct TrackedBody {
  std::string name;
  bool on_flange = false;                        // else fixed in the world (robot base frame)
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  // m: in the flange frame, or in the world
};

struct TrackerParams {
  int64_t period_ns = 4'000'000;  // 250 Hz
  int64_t latency_ns = 4'000'000;
  double noise_m = 1e-4;  // standard deviation per axis
  //! m: distance from the station at which the noise is noise_m; 0: the same everywhere
  double noise_reference_distance_m = 0.0;
  //! s: standard deviation of the true sample time about its stamp; 0: none
  double jitter_s = 0.0;
  FieldDistortionParams distortion;  //!< the field's warp (all trackers)
  Eigen::Isometry3d base_station = Eigen::Isometry3d::Identity();  // station pose in robot base
  std::vector<TrackedBody> bodies;  // at most kMaxSensors, in the order they are reported
  uint64_t seed = 1;
};

class Tracker : public Sensor {
 public:
  explicit Tracker(const TrackerParams& p);
  int samples() const override { return static_cast<int>(p_.bodies.size()); }
  SampleFaults sampleFaults() const override { return SampleFaults::kTracker; }
  void describe(std::vector<SensorInfo>& out) const override;
  void reset() override;
  void measure(const SensorContext& c, std::span<SensorSample> out) override;
  void visitState(StateArchive& a) override {
    a(rng_), a(has_previous_), a(previous_ns_), a.eigen(previous_pos_);
    a.eigen(previous_rot_.coeffs());
    a(next_sample_ns_), a(head_), a(count_), a(latest_);
    a.ring(pending_, static_cast<uint64_t>(head_), static_cast<uint64_t>(count_));
  }

  // Called once per control period with the time and the true flange pose then.
  void update(int64_t time_ns, const Eigen::Vector3d& flange_pos,
              const Eigen::Quaterniond& flange_rot);
  // The newest sample of tracker `body` whose latency has passed.
  const TrackerFrame& latest(int body) const { return latest_[static_cast<size_t>(body)]; }
  const TrackerParams& params() const { return p_; }

 private:
  static constexpr int kQueue = 64;
  using SampleSet = std::array<TrackerFrame, kMaxSensors>;
  TrackerFrame measureBody(int64_t t, const Eigen::Vector3d& world, const Eigen::Matrix3d& rot);
  void takeSampleSet(int64_t t, const Eigen::Vector3d& flange_pos,
                     const Eigen::Quaterniond& flange_rot);
  TrackerParams p_;
  Eigen::Isometry3d station_inv_;
  FieldDistortion distortion_;
  Rng rng_;
  // The flange pose of the previous period, to place a jittered sample in time.
  bool has_previous_ = false;
  int64_t previous_ns_ = 0;
  Eigen::Vector3d previous_pos_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond previous_rot_ = Eigen::Quaterniond::Identity();
  int64_t next_sample_ns_ = 0;
  std::array<SampleSet, kQueue> pending_{};
  int head_ = 0, count_ = 0;
  SampleSet latest_{};
};

// `kind: tracker` in the emulator config.
SensorBuilder readTracker(const YamlReader& entry);

}  // namespace hil::emu
