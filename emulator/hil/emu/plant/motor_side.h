#pragma once
// One substep of a joint's motor side (semi-implicit Euler). Viscous friction is taken
// implicitly and Coulomb friction as a velocity-level stick/slip impulse, so both are
// stable at any substep and the motor truly sticks when the net torque is below the
// Coulomb level (the breakaway level from rest, when the joint has stiction).
#include <algorithm>
#include <cmath>

#include "hil/emu/plant/plant_model.h"

namespace hil::emu {

struct MotorSideResult {
  double phi;
  double phid;
};

inline MotorSideResult stepMotorSide(const JointDriveTrain& j, double phi, double phid,
                                     double motor_torque, double spring_torque, bool brake,
                                     double h) {
  if (brake) return {phi, 0.0};
  const double b = j.reflectedInertia();
  // Free velocity with the drive, the spring and (implicit) viscous friction.
  double v = (phid + h / b * (j.gear_ratio * motor_torque - spring_torque)) /
             (1.0 + h * j.viscous_friction / b);
  // Coulomb: the largest velocity change friction can cause in one substep, at the
  // level of the speed the substep starts from (the breakaway level from rest); with
  // bristles the caller has put friction into spring_torque.
  if (j.errors.presliding > 0.0) return {phi + h * v, v};
  const double dv_max = h * j.frictionLevel(std::abs(phid)) / b;
  if (std::abs(v) <= dv_max) {
    v = 0.0;
  } else {
    v -= std::copysign(dv_max, v);
  }
  return {phi + h * v, v};
}

// Half a kick of the motor side's velocity in the elastic arm's leapfrog: `accel` is the
// smooth part (drive less spring, over B). Viscous friction explicit in the first half and
// implicit in the second (together the trapezoidal rule: second order, A-stable); Coulomb
// friction as in stepMotorSide, an impulse of at most dt F / B that sticks the motor
// (with bristles it is part of `accel`).
inline double motorKick(const JointDriveTrain& j, double phid, double accel, double dt,
                        bool second_half, bool brake) {
  if (brake) return 0.0;
  const double b = j.reflectedInertia();
  double v = second_half ? (phid + dt * accel) / (1.0 + dt * j.viscous_friction / b)
                         : phid + dt * (accel - j.viscous_friction / b * phid);
  if (j.errors.presliding > 0.0) return v;
  const double dv_max = dt * j.frictionLevel(std::abs(phid)) / b;
  if (std::abs(v) <= dv_max) return 0.0;
  return v - std::copysign(dv_max, v);
}

}  // namespace hil::emu
