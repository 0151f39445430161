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

#include "hil/emu/sensors/mounted_sensor.h"
#include "hil/emu/sensors/sensor.h"
#include "hil/util/rng.h"
#include "hil/util/yaml_reader.h"

namespace hil::emu {

class DisplacementProbe : public Sensor, public MountedSensor {
 public:
  explicit DisplacementProbe(std::string name = "probe") : name_(std::move(name)) {}
  void describe(std::vector<SensorInfo>& out) const override {
    out.push_back({"probe", name_, "world", "axis", 0.0, 0.0, {"gap"}, {"m"}});
  }
  MountedSensor* mounted() override { return this; }
  void reset() override { unmount(); }
  // The mounting too: a probe is set over the session, not by the config.
  void visitState(StateArchive& a) override {
    a(s_.enabled), a(s_.link), a.eigen(s_.point_in_link), a.eigen(s_.axis), a(s_.range_m);
    a(s_.noise_m), a(s_.seed), a.eigen(zero_), a(rng_), a(valid_), a(gap_m_);
  }
  void measure(const SensorContext& c, std::span<SensorSample> out) override {
    if (s_.enabled) update(c.plant.pointOnLink(c.state, s_.link, s_.point_in_link));
    out[0] = reading(c.time_ns);
  }

  // A link of the arm, a finite point within 3 m, a non-zero axis, range (0, 0.1] m,
  // noise [0, 1e-3] m.
  bool check(const ProbeSetting& s, int dof, WireError& error) const override {
    const bool ok = s.link >= 0 && s.link < dof && s.point_in_link.allFinite() &&
                    s.point_in_link.cwiseAbs().maxCoeff() <= 3.0 && s.axis.allFinite() &&
                    s.axis.cwiseAbs().maxCoeff() <= 10.0 && s.axis.norm() >= 0.5 &&
                    std::isfinite(s.range_m) && s.range_m > 0.0 && s.range_m <= 0.1 &&
                    std::isfinite(s.noise_m) && s.noise_m >= 0.0 && s.noise_m <= 1e-3;
    if (!ok) {
      error = {ErrorCode::kOutOfRange,
               "probe needs link 1-" + std::to_string(dof) +
                   ", a finite point within 3 m, a non-zero axis, range (0, 0.1] m and noise "
                   "[0, 1e-3] m"};
    }
    return ok;
  }
  void mount(const ProbeSetting& s, const Eigen::Vector3d& target_now) override {
    s_ = s;
    zero_ = target_now;
    rng_.reseed(s.seed);
    valid_ = false;
    gap_m_ = 0.0;
  }
  void unmount() override { s_.enabled = false, valid_ = false, gap_m_ = 0.0; }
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
  SensorSample reading(int64_t time_ns) const override {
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
