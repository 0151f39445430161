#pragma once
// The motor side's friction as a bristle (LuGre) model, for a joint with a pre-sliding
// displacement p (DriveTrainErrors::presliding): the contact deflects by z before it
// slips, so friction is a smooth function of the state and a reversal is resolved inside
// the substep instead of by a stick/slip impulse (first order in the substep):
//   z' = v - |v| z sigma0 / g(v),   tau_f = sigma0 z + sigma1 z'
// with g the Coulomb/Stribeck level (frictionLevel), sigma0 = g(0) / p (the breakaway
// torque at a deflection p) and sigma1 = 2 sqrt(sigma0 B) (the rotor critically damped
// on its bristles). Steady sliding gives tau_f = g(v) sign(v), the impulse model's level.
#include <cmath>

#include "hil/emu/plant/plant_model.h"

namespace hil::emu {

inline double bristleStiffness(const JointDriveTrain& j) {
  return j.frictionLevel(0.0) / j.errors.presliding;
}

inline double bristleDamping(const JointDriveTrain& j) {
  return 2.0 * std::sqrt(bristleStiffness(j) * j.reflectedInertia());
}

// The rate at which sliding at speed v relaxes z to its steady g(v) sign(v) / sigma0.
inline double bristleRelaxation(const JointDriveTrain& j, double v) {
  const double level = j.frictionLevel(std::abs(v));
  return level > 0.0 ? std::abs(v) * bristleStiffness(j) / level : 0.0;
}

// Friction torque on the motor side (opposing its motion) at deflection z and speed v.
inline double bristleTorque(const JointDriveTrain& j, double z, double v) {
  const double zd = v - bristleRelaxation(j, v) * z;
  return bristleStiffness(j) * z + bristleDamping(j) * zd;
}

// z after a substep h at the constant speed v (the leapfrog's midpoint speed): the
// linear ODE solved exactly, so it is stable however fast sliding relaxes it.
inline double bristleDrift(const JointDriveTrain& j, double z, double v, double h) {
  const double a = bristleRelaxation(j, v);
  if (a * h < 1e-9) return z + h * (v - a * z);
  const double steady = v / a;
  return steady + (z - steady) * std::exp(-a * h);
}

}  // namespace hil::emu
