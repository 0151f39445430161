#pragma once
// A sensor the session mounts against the arm while a scenario runs, not the config: a
// displacement probe on its stand, aimed at a point on a link. The scenario lists it;
// it reads nothing until mounted.
#include <Eigen/Core>
#include <cstdint>

#include "hil/wire/error_code.h"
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

class MountedSensor {
 public:
  virtual ~MountedSensor() = default;
  // False (and why) for a setting it cannot take on an arm of `dof` links.
  virtual bool check(const ProbeSetting& s, int dof, WireError& error) const = 0;
  // Mounts it (the setting checked, its axis a unit vector); `target_now` is where the
  // link point is now (the zero).
  virtual void mount(const ProbeSetting& s, const Eigen::Vector3d& target_now) = 0;
  virtual void unmount() = 0;
  // What it reads now, as a sample taken at `time_ns`.
  virtual SensorSample reading(int64_t time_ns) const = 0;
};

}  // namespace hil::emu
