#include "hil/emu/sensors/tracker.h"

#include <stdexcept>

#include "hil/util/yaml_shapes.h"

namespace hil::emu {

Tracker::Tracker(const TrackerParams& p)
    : p_(p),
      station_inv_(p.base_station.inverse()),
      distortion_(p.distortion, station_inv_ * p.distortion.centre_m) {
  if (p_.period_ns <= 0) throw std::invalid_argument("tracker period must be > 0");
  if (p_.latency_ns < 0 || p_.latency_ns / p_.period_ns + 2 > kQueue) {
    throw std::invalid_argument("tracker latency must be within 62 sample periods");
  }
  if (p_.bodies.empty() || p_.bodies.size() > static_cast<size_t>(kMaxSensors)) {
    throw std::invalid_argument("a tracking system has 1 to 8 trackers");
  }
  reset();
}

void Tracker::describe(std::vector<SensorInfo>& out) const {
  for (const TrackedBody& b : p_.bodies) {
    out.push_back({"tracker",
                   b.name,
                   b.on_flange ? "flange" : "world",
                   "station",
                   1e9 / static_cast<double>(p_.period_ns),
                   static_cast<double>(p_.latency_ns) * 1e-9,
                   {"x", "y", "z", "qw", "qx", "qy", "qz"},
                   {"m", "m", "m", "1", "1", "1", "1"}});
  }
}

void Tracker::reset() {
  rng_.reseed(p_.seed);
  next_sample_ns_ = 0;
  head_ = count_ = 0;
  latest_ = SampleSet{};
  has_previous_ = false;
}

TrackerFrame Tracker::measureBody(int64_t t, const Eigen::Vector3d& world,
                                  const Eigen::Matrix3d& rot) {
  const Eigen::Vector3d truth = station_inv_ * world;
  Eigen::Vector3d meas = truth;
  if (distortion_.active()) meas += distortion_(truth);
  double sigma = p_.noise_m;
  if (p_.noise_reference_distance_m > 0.0) {
    const double rel = truth.norm() / p_.noise_reference_distance_m;
    sigma *= rel * rel;
  }
  for (int i = 0; i < 3; ++i) meas[i] += sigma * rng_.normal();
  const Eigen::Quaterniond q(station_inv_.linear() * rot);
  TrackerFrame f;
  f.valid = true;
  f.sample_time_ns = t;
  f.position_m = {meas.x(), meas.y(), meas.z()};
  f.orientation_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return f;
}

// The set is stamped `t` but taken at t + jitter: the flange pose then, linear in time
// through this period's pose and the previous one (the flange moves smoothly over the
// fraction of a millisecond a jitter spans).
void Tracker::takeSampleSet(int64_t t, const Eigen::Vector3d& flange_pos,
                            const Eigen::Quaterniond& flange_rot) {
  Eigen::Vector3d pos = flange_pos;
  Eigen::Quaterniond rot = flange_rot;
  if (p_.jitter_s > 0.0) {
    const double jitter_ns = p_.jitter_s * 1e9 * rng_.normal();
    if (has_previous_ && t > previous_ns_) {
      const double s = 1.0 + jitter_ns / static_cast<double>(t - previous_ns_);
      pos = previous_pos_ + s * (flange_pos - previous_pos_);
      rot = previous_rot_.slerp(s, flange_rot).normalized();
    }
  }
  SampleSet& set = pending_[static_cast<size_t>((head_ + count_) % kQueue)];
  const Eigen::Matrix3d r = rot.toRotationMatrix();
  for (size_t i = 0; i < p_.bodies.size(); ++i) {
    const TrackedBody& b = p_.bodies[i];
    // Fixed trackers sit with their axes along the robot base's.
    set[i] = b.on_flange ? measureBody(t, pos + r * b.at, r)
                         : measureBody(t, b.at, Eigen::Matrix3d::Identity());
  }
}

void Tracker::update(int64_t t, const Eigen::Vector3d& flange_pos,
                     const Eigen::Quaterniond& flange_rot) {
  if (t >= next_sample_ns_ && count_ < kQueue) {
    takeSampleSet(t, flange_pos, flange_rot);
    ++count_;
    next_sample_ns_ += p_.period_ns;
    if (next_sample_ns_ <= t) next_sample_ns_ = t + p_.period_ns;
  }
  has_previous_ = true;
  previous_ns_ = t;
  previous_pos_ = flange_pos;
  previous_rot_ = flange_rot;
  while (count_ > 0) {
    const SampleSet& s = pending_[static_cast<size_t>(head_)];
    if (s[0].sample_time_ns + p_.latency_ns > t) break;
    latest_ = s;
    head_ = (head_ + 1) % kQueue;
    --count_;
  }
}

void Tracker::measure(const SensorContext& c, std::span<SensorSample> out) {
  update(c.time_ns, c.flange.position, c.flange.orientation);
  for (size_t i = 0; i < p_.bodies.size(); ++i) out[i] = sampleOf(latest_[i]);
}

namespace {

// `distortion:` of a tracker: the field's warp over the working ball.
FieldDistortionParams readDistortion(const YamlReader& d) {
  d.onlyKeys({"peak_m", "radius_m", "centre_m", "seed"});
  FieldDistortionParams p;
  p.peak_m = d.number("peak_m", 0.0, 0.01);
  p.radius_m = d.number("radius_m", 0.01, 10.0);
  p.centre_m = readVector(d, "centre_m", 10.0);
  p.seed = static_cast<uint64_t>(d.integer("seed", 0, INT64_MAX, 1));
  return p;
}

}  // namespace

SensorBuilder readTracker(const YamlReader& t) {
  t.onlyKeys({"kind", "rate_hz", "latency_s", "noise_m", "noise_reference_distance_m", "jitter_s",
              "distortion", "base_station", "seed", "trackers"});
  TrackerParams p;
  p.period_ns = std::llround(1e9 / t.number("rate_hz", 1.0, 1e5, 250.0));
  p.latency_ns = std::llround(t.number("latency_s", 0.0, 0.2, 0.004) * 1e9);
  p.noise_m = t.number("noise_m", 0.0, 0.1, 1e-4);
  p.noise_reference_distance_m = t.number("noise_reference_distance_m", 0.1, 100.0, 0.0);
  p.jitter_s = t.number("jitter_s", 0.0, 0.002, 0.0);
  if (t.has("distortion")) p.distortion = readDistortion(t.child("distortion"));
  if (t.has("base_station")) p.base_station = readPose(t.child("base_station"));
  p.seed = static_cast<uint64_t>(t.integer("seed", 0, INT64_MAX, 1));
  const auto bodies = t.list("trackers");
  if (bodies.empty() || bodies.size() > static_cast<size_t>(kMaxSensors)) {
    t.fail("trackers", "lists 1 to " + std::to_string(kMaxSensors) + " trackers");
  }
  for (const YamlReader& b : bodies) {
    b.onlyKeys({"name", "on", "at_m"});
    const std::string on = b.text("on");
    if (on != "flange" && on != "world") b.fail("on", "must be flange or world, not '" + on + "'");
    p.bodies.push_back({b.text("name"), on == "flange", readVector(b, "at_m", 5.0)});
  }
  if (p.latency_ns / p.period_ns + 2 > 64) t.fail("latency_s", "at most 62 sample periods");
  return [p] { return std::make_unique<Tracker>(p); };
}

}  // namespace hil::emu
