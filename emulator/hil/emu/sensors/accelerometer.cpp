#include "hil/emu/sensors/accelerometer.h"

#include <cmath>
#include <stdexcept>

#include "hil/util/yaml_shapes.h"

namespace hil::emu {

Accelerometer::Accelerometer(const AccelerometerParams& p) : p_(p), sensitivity_(sensitivity()) {
  if (p_.channels.empty() || p_.channels.size() > 3) {
    throw std::invalid_argument("an accelerometer reports 1 to 3 axes");
  }
  if (p_.period_ns > 0 && p_.latency_ns / p_.period_ns + 2 > kQueue) {
    throw std::invalid_argument("accelerometer latency must be within 62 sample periods");
  }
  reset();
}

void Accelerometer::describe(std::vector<SensorInfo>& out) const {
  SensorInfo s{"accelerometer",
               p_.name,
               p_.mounted_on,
               "sensor",
               p_.period_ns > 0 ? 1e9 / static_cast<double>(p_.period_ns) : 0.0,
               static_cast<double>(p_.latency_ns) * 1e-9,
               {},
               {}};
  for (int c : p_.channels) {
    s.channels.push_back(std::string(1, "xyz"[c]));
    s.units.push_back("m/s^2");
  }
  out.push_back(s);
}

void Accelerometer::reset() {
  rng_.reseed(p_.seed);
  next_sample_ns_ = 0;
  head_ = count_ = 0;
  latest_ = SensorSample{};
  filtered_.setZero();
  filtered_time_ns_ = -1;
}

Eigen::Matrix3d Accelerometer::sensitivity() const {
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  s.diagonal() += p_.scale_factor_rel;
  for (int k = 0; k < 3; ++k) s(k, (k + 1) % 3) = s((k + 1) % 3, k) = p_.cross_axis_rel[k];
  return s;
}

// A first-order low-pass, stepped exactly for the time since its last input (the input
// held over it): it follows the plant at every period it is measured in, not only at
// its own samples.
const Eigen::Vector3d& Accelerometer::lowPass(int64_t t, const Eigen::Vector3d& f) {
  if (filtered_time_ns_ < 0) {
    filtered_ = f;  // switched on at rest on its input: no start-up transient
  } else {
    const double dt = static_cast<double>(t - filtered_time_ns_) * 1e-9;
    filtered_ += (1.0 - std::exp(-2.0 * M_PI * p_.bandwidth_hz * dt)) * (f - filtered_);
  }
  filtered_time_ns_ = t;
  return filtered_;
}

Eigen::Vector3d Accelerometer::specificForce(const SensorContext& c) const {
  const ArmPlant::PointMotion m = c.plant.pointMotion(c.state, p_.link, p_.at);
  const Eigen::Vector3d f_world = m.acceleration - c.plant.model().gravity;
  return (m.rotation * p_.axes_in_link).transpose() * f_world;
}

SensorSample Accelerometer::take(int64_t t, const Eigen::Vector3d& f) {
  SensorSample s;
  s.valid = true;
  s.sample_time_ns = t;
  s.value_count = static_cast<int>(p_.channels.size());
  const double lsb =
      p_.resolution_bits > 0 ? 2.0 * p_.range_mps2 / std::ldexp(1.0, p_.resolution_bits) : 0.0;
  for (size_t k = 0; k < p_.channels.size(); ++k) {
    const auto axis = p_.channels[k];
    double v = f[axis] + p_.bias_mps2[axis] + p_.noise_mps2 * rng_.normal();
    if (p_.range_mps2 > 0.0) v = std::fmax(-p_.range_mps2, std::fmin(p_.range_mps2, v));
    if (lsb > 0.0) v = std::round(v / lsb) * lsb;
    s.values[k] = v;
  }
  return s;
}

void Accelerometer::measure(const SensorContext& c, std::span<SensorSample> out) {
  Eigen::Vector3d f = specificForce(c);
  if (!sensitivity_.isIdentity(0.0)) f = sensitivity_ * f;  // an ideal part: bit for bit as before
  if (p_.bandwidth_hz > 0.0) f = lowPass(c.time_ns, f);
  if (c.time_ns >= next_sample_ns_ && count_ < kQueue) {
    pending_[static_cast<size_t>((head_ + count_) % kQueue)] = take(c.time_ns, f);
    ++count_;
    next_sample_ns_ =
        p_.period_ns > 0 ? std::max(next_sample_ns_ + p_.period_ns, c.time_ns + 1) : c.time_ns + 1;
  }
  while (count_ > 0) {
    const SensorSample& s = pending_[static_cast<size_t>(head_)];
    if (s.sample_time_ns + p_.latency_ns > c.time_ns) break;
    latest_ = s;
    head_ = (head_ + 1) % kQueue;
    --count_;
  }
  out[0] = latest_;
}

SensorBuilder readAccelerometer(const YamlReader& a, const RobotDescription& robot) {
  a.onlyKeys({"kind", "name", "link", "at_m", "rpy_deg", "axes", "rate_hz", "latency_s",
              "noise_mps2", "bias_mps2", "scale_factor_rel", "cross_axis_rel", "bandwidth_hz",
              "range_mps2", "resolution_bits", "seed"});
  AccelerometerParams p;
  p.name = a.text("name", p.name);
  p.mounted_on = a.text("link");
  const Eigen::Vector3d at = a.has("at_m") ? readVector(a, "at_m", 5.0) : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d mount =
      a.has("rpy_deg") ? readRpy(a, "rpy_deg") : Eigen::Matrix3d::Identity().eval();
  const int last = static_cast<int>(robot.dof()) - 1;
  p.link = -1;
  for (size_t i = 0; i < robot.links.size(); ++i) {
    if (robot.joints[i].child_link == p.mounted_on) p.link = static_cast<int>(i);
  }
  if (p.mounted_on == "flange") {
    p.link = last;
    p.at = robot.flange * at;
    p.axes_in_link = robot.flange.linear() * mount;
  } else if (p.link >= 0) {
    p.at = at;
    p.axes_in_link = mount;
  } else {
    a.fail("link",
           "no moving link '" + p.mounted_on + "' in " + robot.source_file + " (or flange)");
  }
  if (a.has("axes")) {
    p.channels.clear();
    for (const YamlReader& ax : a.list("axes")) {
      const std::string n = ax.node().as<std::string>("");
      if (n != "x" && n != "y" && n != "z") a.fail("axes", "are x, y or z, not '" + n + "'");
      p.channels.push_back(n == "x" ? 0 : n == "y" ? 1 : 2);
    }
    if (p.channels.empty() || p.channels.size() > 3) a.fail("axes", "lists 1 to 3 axes");
  }
  const double rate = a.number("rate_hz", 0.0, 1e5, 0.0);
  p.period_ns = rate > 0.0 ? std::llround(1e9 / rate) : 0;
  p.latency_ns = std::llround(a.number("latency_s", 0.0, 0.2, 0.0) * 1e9);
  p.noise_mps2 = a.number("noise_mps2", 0.0, 100.0, 0.0);
  if (a.has("bias_mps2")) p.bias_mps2 = readVector(a, "bias_mps2", 100.0);
  if (a.has("scale_factor_rel")) p.scale_factor_rel = readVector(a, "scale_factor_rel", 0.2);
  if (a.has("cross_axis_rel")) p.cross_axis_rel = readVector(a, "cross_axis_rel", 0.1);
  p.bandwidth_hz = a.number("bandwidth_hz", 0.0, 1e5, 0.0);
  p.range_mps2 = a.number("range_mps2", 0.0, 1e4, 0.0);
  p.resolution_bits = static_cast<int>(a.integer("resolution_bits", 0, 32, 0));
  if (p.resolution_bits > 0 && p.range_mps2 == 0.0) {
    a.fail("resolution_bits", "needs range_mps2 (the resolution spans -range..+range)");
  }
  p.seed = static_cast<uint64_t>(a.integer("seed", 0, INT64_MAX, 1));
  if (p.period_ns > 0 && p.latency_ns / p.period_ns + 2 > 64) {
    a.fail("latency_s", "at most 62 sample periods");
  }
  return [p] { return std::make_unique<Accelerometer>(p); };
}

}  // namespace hil::emu
