#pragma once
// Typed views of the sensor samples a feedback frame carries, and finding a sensor by
// name in the handshake.
#include <array>
#include <cstdint>
#include <string>

#include "hil/wire/frames.h"

namespace hil {

// A tracker's pose sample: channels x, y, z (m) and qw, qx, qy, qz.
struct TrackerFrame {
  bool valid = false;
  int64_t sample_time_ns = 0;
  std::array<double, 3> position_m{};
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};
};

inline TrackerFrame trackerPose(const SensorSample& s) {
  TrackerFrame t;
  t.valid = s.valid && s.value_count == 7;
  t.sample_time_ns = s.sample_time_ns;
  if (s.value_count != 7) return t;
  t.position_m = {s.values[0], s.values[1], s.values[2]};
  t.orientation_wxyz = {s.values[3], s.values[4], s.values[5], s.values[6]};
  return t;
}

inline SensorSample sampleOf(const TrackerFrame& t) {
  SensorSample s;
  s.valid = t.valid;
  s.sample_time_ns = t.sample_time_ns;
  s.value_count = 7;
  s.values = {t.position_m[0],       t.position_m[1],       t.position_m[2],
              t.orientation_wxyz[0], t.orientation_wxyz[1], t.orientation_wxyz[2],
              t.orientation_wxyz[3]};
  return s;
}

// The index of the sensor named `name`, or -1.
inline int findSensor(const HandshakeInfo& h, const std::string& name) {
  for (size_t i = 0; i < h.sensors.size(); ++i) {
    if (h.sensors[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace hil
