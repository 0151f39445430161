#pragma once
// The reducer and motor of an elastic joint as a real unit has them (plant_model.h's
// DriveTrainErrors): the spring with its lost motion and transmission error, the
// output bearing's friction, and the motor's cogging and torque ripple. With every
// error at zero each function gives exactly what the ideal drive train gave.
#include <algorithm>
#include <cmath>

#include "hil/emu/plant/plant_model.h"

namespace hil::emu {

// e(phi): how far the output is ahead of phi (rad at the joint).
inline double transmissionError(const DriveTrainErrors& e, double phi) {
  double sum = 0.0;
  for (const Harmonic& h : e.transmission) {
    if (h.amplitude != 0.0) sum += h.at(phi);
  }
  return sum;
}

// The torque the reducer passes from the motor side to the link. Within the lost motion
// the teeth do not touch: no stiffness and no damping. The damping term leaves out the
// transmission error's rate (e' phi', under 1 % of phi' for these amplitudes).
inline double springTorque(const JointDriveTrain& j, double phi, double phid, double q, double qd) {
  const DriveTrainErrors& e = j.errors;
  double d = phi - q;
  if (e.transmission[0].amplitude != 0.0 || e.transmission[1].amplitude != 0.0)
    d += transmissionError(e, phi);
  const double half = 0.5 * e.backlash;
  if (half > 0.0) {
    if (std::abs(d) <= half) return 0.0;
    d -= std::copysign(half, d);
  }
  return j.stiffness * d + j.spring_damping * (phid - qd);
}

// The motor-side angle phi at which the spring carries `torque` with the link at q (at
// rest): the dead band taken up on the loaded flank, the transmission error inverted by
// fixed-point iteration (it converges: |e'| << 1).
inline double phiCarrying(const JointDriveTrain& j, double q, double torque) {
  double wind = torque / j.stiffness;
  if (torque != 0.0) wind += std::copysign(0.5 * j.errors.backlash, torque);
  double phi = q + wind;
  for (int it = 0; it < 4; ++it) phi = q + wind - transmissionError(j.errors, phi);
  return phi;
}

// The torque at the motor shaft for the current-loop torque `tau` at motor-side angle
// phi (joint units): ripple and cogging are periodic in the motor angle N phi.
inline double shaftTorque(const JointDriveTrain& j, double tau, double phi) {
  const DriveTrainErrors& e = j.errors;
  if (e.cogging.amplitude == 0.0 && e.ripple.amplitude == 0.0) return tau;
  const double theta_m = j.gear_ratio * phi;
  return tau * (1.0 + e.ripple.at(theta_m)) + e.cogging.at(theta_m);
}

// The output bearing's Coulomb friction, linear within +-band (rad/s) around rest: the
// band keeps the explicit step stable (ArmPlant chooses it from the link inertia).
inline double outputFriction(const JointDriveTrain& j, double qd, double band) {
  if (j.errors.output_friction == 0.0) return 0.0;
  return -j.errors.output_friction * std::clamp(qd / band, -1.0, 1.0);
}

}  // namespace hil::emu
