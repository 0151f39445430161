#pragma once
// A capacitance displacement probe (Lion Precision CPL190-like, the DOB-DPF paper's
// section 3.3) on a stand: it reads the change of its gap to a point on a link, along its
// axis, since it was set. Noise, a +-range and a 16-bit reading like the amplifier's
// analog output on a 16-bit ADC; beyond the range the reading is marked invalid.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "hil/util/rng.h"
#include "hil/wire/frames.h"

namespace hil::emu {

struct ProbeSetting {
  bool enabled = false;
  int link = 0;                                             // 0-based
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();  // m, the link's URDF frame
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitZ();         // world, unit: the gap grows along it
  double range_m = 1.25e-3;
  double noise_m = 2e-8;  // RMS, at the 1 kHz sampling
  uint64_t seed = 1;
};

class DisplacementProbe {
 public:
  // Mounts the probe; `target_now` is where the link point is now (the zero).
  void set(const ProbeSetting& s, const Eigen::Vector3d& target_now) {
    s_ = s;
    zero_ = target_now;
    rng_.reseed(s.seed);
    reading_ = ProbeFrame{};
  }
  void remove() { s_.enabled = false, reading_ = ProbeFrame{}; }
  const ProbeSetting& setting() const { return s_; }
  void update(const Eigen::Vector3d& target) {
    if (!s_.enabled) return;
    double gap = (target - zero_).dot(s_.axis) + s_.noise_m * rng_.normal();
    const double lsb = 2.0 * s_.range_m / 65536.0;
    reading_.valid = std::abs(gap) <= s_.range_m;
    gap = std::round(gap / lsb) * lsb;
    reading_.gap_m = std::fmax(-s_.range_m, std::fmin(s_.range_m, gap));
  }
  const ProbeFrame& reading() const { return reading_; }

 private:
  ProbeSetting s_;
  Eigen::Vector3d zero_ = Eigen::Vector3d::Zero();
  Rng rng_{1};
  ProbeFrame reading_;
};

}  // namespace hil::emu
