#pragma once
// A MEMS accelerometer fixed to a link (the acceleration-based DOB paper's sensor at the
// end effector): it measures the specific force, the acceleration of its point minus
// gravity, in its own axes, from the plant's own accelerations (the forward dynamics of
// the last substep, not differences of positions). Sampled at its rate, delivered after
// its latency, with white noise per sample, a fixed bias, a finite resolution over its
// range and saturation at the range; the axes it reports are a subset of x, y, z. A real
// part's imperfections besides: each axis's scale-factor error, the cross-axis coupling
// of axes not quite at right angles, and the bandwidth of its internal low-pass filter.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/emu/sensors/sensor.h"
#include "hil/robot/robot_description.h"
#include "hil/util/rng.h"
#include "hil/util/yaml_reader.h"

namespace hil::emu {

struct AccelerometerParams {
  std::string name = "accelerometer";
  std::string mounted_on;                        // the URDF link name, or "flange"
  int link = 0;                                  // 0-based: the link moved by joint `link`
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  // in the link's URDF frame
  Eigen::Matrix3d axes_in_link = Eigen::Matrix3d::Identity();  // sensor axes, link frame
  std::vector<int> channels{0, 1, 2};                          // 0 x, 1 y, 2 z
  int64_t period_ns = 0;                                       // 0: every control period
  int64_t latency_ns = 0;
  double noise_mps2 = 0.0;  // RMS per sample
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  // Sensitivity: I + diag(scale_factor_rel) + the symmetric coupling of non-orthogonal
  // axes (x-y, y-z, z-x: each pair tilted toward each other by that much, rad).
  Eigen::Vector3d scale_factor_rel = Eigen::Vector3d::Zero();
  Eigen::Vector3d cross_axis_rel = Eigen::Vector3d::Zero();
  double bandwidth_hz = 0.0;  // 0: none; else a first-order low-pass before sampling
  double range_mps2 = 0.0;    // 0: unlimited; else saturates at +-range
  int resolution_bits = 0;    // 0: ideal; else over -range..+range
  uint64_t seed = 1;
};

class Accelerometer : public Sensor {
 public:
  explicit Accelerometer(const AccelerometerParams& p);
  void describe(std::vector<SensorInfo>& out) const override;
  SampleFaults sampleFaults() const override { return SampleFaults::kAccelerometer; }
  void reset() override;
  void measure(const SensorContext& c, std::span<SensorSample> out) override;
  void visitState(StateArchive& a) override {
    a(rng_), a(next_sample_ns_), a(head_), a(count_), a(latest_);
    a.ring(pending_, static_cast<uint64_t>(head_), static_cast<uint64_t>(count_));
    if (p_.bandwidth_hz > 0.0) a.eigen(filtered_), a(filtered_time_ns_);  // without: as before
  }
  // The specific force at the sensor, in its axes, without noise and quantization.
  Eigen::Vector3d specificForce(const SensorContext& c) const;
  // The part's sensitivity matrix (scale factors and cross-axis coupling).
  Eigen::Matrix3d sensitivity() const;

 private:
  static constexpr int kQueue = 64;
  SensorSample take(int64_t t, const Eigen::Vector3d& f);
  const Eigen::Vector3d& lowPass(int64_t t, const Eigen::Vector3d& f);
  AccelerometerParams p_;
  Eigen::Matrix3d sensitivity_;
  Eigen::Vector3d filtered_ = Eigen::Vector3d::Zero();  // the low-pass filter's output
  int64_t filtered_time_ns_ = -1;                       // when it was; -1: never
  Rng rng_;
  int64_t next_sample_ns_ = 0;
  std::array<SensorSample, kQueue> pending_{};
  int head_ = 0, count_ = 0;
  SensorSample latest_;
};

// `kind: accelerometer` in the emulator config (link names checked against the robot).
SensorBuilder readAccelerometer(const YamlReader& entry, const RobotDescription& robot);

}  // namespace hil::emu
