#pragma once
// A joint's hard stops on the link side: a stiff, damped spring beyond the URDF limits
// [lower, upper], unilateral (it pushes the link out and never pulls it into the stop,
// so a link leaving the stop is not held by the damper). Exactly zero inside the limits.
#include <algorithm>

namespace hil::emu {

struct EndStop {
  double lower = 0.0, upper = 0.0;  // rad
  double stiffness = 0.0;           // N m / rad
  double damping = 0.0;             // N m s / rad

  bool active(double q) const { return q > upper || q < lower; }
  // N m at link angle q (rad) and velocity qd (rad/s); only called when active(q).
  double torque(double q, double qd) const {
    if (q > upper) return std::min(0.0, -stiffness * (q - upper) - damping * qd);
    return std::max(0.0, stiffness * (lower - q) - damping * qd);
  }
};

}  // namespace hil::emu
