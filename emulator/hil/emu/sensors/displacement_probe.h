#pragma once
// A capacitance displacement probe (Lion Precision CPL190-like, the DOB-DPF paper's
// section 3.3) on a stand: it reads the change of its gap to a point on a link, along its
// axis, since it was set. Noise, a +-range and a 16-bit reading like the amplifier's
// analog output on a 16-bit ADC; beyond the range the reading is marked invalid. The
// scenario lists it; the session mounts it against a link (SetProbe), invalid until then.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>

#include "hil/emu/sensors/sensor.h"
#include "hil/util/rng.h"
#include "hil/util/yaml_reader.h"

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

class DisplacementProbe : public Sensor {
 public:
  explicit DisplacementProbe(std::string name = "probe") : name_(std::move(name)) {}
  void describe(std::vector<SensorInfo>& out) const override {
    out.push_back({"probe", name_, "world", "axis", 0.0, 0.0, {"gap"}, {"m"}});
  }
  void reset() override { remove(); }
  // The mounting too: a probe is set over the session, not by the config.
  void visitState(StateArchive& a) override {
    a(s_.enabled), a(s_.link), a.eigen(s_.point_in_link), a.eigen(s_.axis), a(s_.range_m);
    a(s_.noise_m), a(s_.seed), a.eigen(zero_), a(rng_), a(valid_), a(gap_m_);
  }
  void measure(const SensorContext& c, std::span<SensorSample> out) override {
    if (s_.enabled) update(c.plant.pointOnLink(s_.link, s_.point_in_link));
    out[0] = reading(c.time_ns);
  }

  // Mounts the probe; `target_now` is where the link point is now (the zero).
  void set(const ProbeSetting& s, const Eigen::Vector3d& target_now) {
    s_ = s;
    zero_ = target_now;
    rng_.reseed(s.seed);
    valid_ = false;
    gap_m_ = 0.0;
  }
  void remove() { s_.enabled = false, valid_ = false, gap_m_ = 0.0; }
  const ProbeSetting& setting() const { return s_; }
  void update(const Eigen::Vector3d& target) {
    if (!s_.enabled) return;
    double gap = (target - zero_).dot(s_.axis) + s_.noise_m * rng_.normal();
    const double lsb = 2.0 * s_.range_m / 65536.0;
    valid_ = std::abs(gap) <= s_.range_m;
    gap = std::round(gap / lsb) * lsb;
    gap_m_ = std::fmax(-s_.range_m, std::fmin(s_.range_m, gap));
  }
  // The reading as a sample taken at `time_ns`: the gap's change since it was set.
  SensorSample reading(int64_t time_ns) const {
    SensorSample r;
    r.valid = valid_;
    r.sample_time_ns = time_ns;
    r.value_count = 1;
    r.values[0] = gap_m_;
    return r;
  }

 private:
  std::string name_;
  ProbeSetting s_;
  Eigen::Vector3d zero_ = Eigen::Vector3d::Zero();
  Rng rng_{1};
  bool valid_ = false;
  double gap_m_ = 0.0;
};

// `kind: probe` in the emulator config.
inline SensorBuilder readProbe(const YamlReader& entry) {
  entry.onlyKeys({"kind", "name"});
  const std::string name = entry.text("name", "probe");
  return [name] { return std::make_unique<DisplacementProbe>(name); };
}

}  // namespace hil::emu
