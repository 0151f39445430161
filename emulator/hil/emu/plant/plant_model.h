#pragma once
// The emulated arm's parameters: the as-built robot (nominal URDF plus seeded
// deviations) and, per joint, the drive train of DESIGN.md's plant model. An elastic
// joint:
//
//   motor side (joint units, phi = motor angle / N):
//     B phi'' = N tau_m' - tau_s - tau_friction(phi')       B = J_rotor N^2
//   spring (the reducer's compliance and lost motion), deflection d = phi + e(phi) - q:
//     tau_s = k dz(d) + c (phi' - q') while the teeth touch (|d| > b/2), else 0,
//     dz(d) = d - sign(d) b/2,  e(phi) the transmission error
//   link side (Bullet btMultiBody):
//     M(q) q'' + C q' + G(q) = tau_s - tau_out_friction(q') + tau_ext
//   tau_m' = tau_m (1 + ripple(theta_m)) + cogging(theta_m),  theta_m = N phi
//
// A rigid joint (phi = q): the rotor is armature on the joint,
//   (M(q) + B) q'' + C q' + G(q) = N tau_m' - tau_friction(q') + tau_ext.
// Beyond its URDF limits every joint meets a unilateral spring-damper end stop.
//
// Immutable once built; the changing part lives in PlantState.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hil/emu/plant/plant_state.h"
#include "hil/robot/robot_description.h"

namespace hil::emu {

// A periodic error: amplitude * sin(cycles * angle + phase).
struct Harmonic {
  double amplitude = 0.0;  // in the unit of what it perturbs
  double cycles = 1.0;     // per revolution of the angle it is periodic in
  double phase = 0.0;      // rad (as built: seeded)

  double at(double angle) const { return amplitude * std::sin(cycles * angle + phase); }
};

// The imperfections of a real drive train, each off at zero (DESIGN.md's plant model
// extended; configs/emulator/dobdpf.yaml says why each has its size).
struct DriveTrainErrors {
  double backlash = 0.0;         // rad at the joint: the reducer's lost motion, full band
  double output_friction = 0.0;  // N m: Coulomb friction on the link side (output bearing)
  // rad/s: the output friction is linear within +-this around rest. 0: the narrowest band
  // the substep allows (which then narrows with the substep: the friction law moves with
  // it); set, the law is the same at every substep that can step it.
  double output_friction_band = 0.0;
  // Transmission error: the output lags or leads the ideal phi by these, periodic with
  // the output revolution (carrier, output bearing) and the input revolution (sun shaft).
  // rad at the joint, `cycles` per joint revolution.
  std::array<Harmonic, 2> transmission{};
  // Stiction of the motor side (bearings, seals, the reducer's input stage): near rest
  // the friction rises from the Coulomb level to this breakaway level, falling off with
  // the speed as exp(-(v / stribeck_speed)^2) (Stribeck). N m at the joint; 0 = none.
  double static_friction = 0.0;
  double stribeck_speed = 0.0;  // rad/s at the joint
  // The motor side's pre-sliding displacement (rad at the joint): > 0 makes its friction
  // a bristle model (bristle_friction.h) in place of the stick/slip impulse; 0 = impulse.
  double presliding = 0.0;
  Harmonic cogging{};  // N m at the motor shaft, cycles per motor revolution
  Harmonic ripple{};   // relative ripple of the motor torque, cycles per motor revolution
};

struct JointDriveTrain {
  enum class Kind {
    kElastic,  // motor and link coupled by the reducer's spring
    kRigid,    // motor and link one body through the gear: B = N^2 J_m as armature
  } kind = Kind::kElastic;
  double gear_ratio = 100.0;                // N: motor turns per joint turn
  double rotor_inertia = 1e-4;              // kg m^2 at the motor shaft (motor + reducer input)
  double stiffness = 1e4;                   // N m / rad at the joint
  double spring_damping = 1.0;              // N m s / rad at the joint
  double coulomb_friction = 0.0;            // N m at the joint, motor side
  double viscous_friction = 0.0;            // N m s / rad at the joint, motor side
  double current_loop_time_constant = 0.0;  // s; 0 = the torque follows at once
  bool brake = true;                        // holding brake while the drive is disabled
  double end_stop_stiffness = 0.0;  // N m / rad beyond the URDF limits; 0 = derived by the plant
  double end_stop_damping = 0.0;    // N m s / rad; 0 = about critical for the stiffness
  DriveTrainErrors errors{};

  double reflectedInertia() const { return rotor_inertia * gear_ratio * gear_ratio; }
  // The motor side's friction level at joint-side speed |v| (Coulomb, Stribeck near rest).
  double frictionLevel(double speed) const {
    if (errors.static_friction <= coulomb_friction || errors.stribeck_speed <= 0.0) {
      return coulomb_friction;
    }
    const double r = speed / errors.stribeck_speed;
    return coulomb_friction + (errors.static_friction - coulomb_friction) * std::exp(-r * r);
  }
};

struct PayloadGeometry {
  Eigen::Vector3d com_in_flange = Eigen::Vector3d(0.0, 0.0, 0.03);
  double radius = 0.04;  // a solid cylinder about the flange z axis
  double length = 0.06;
};

struct PlantModel {
  RobotDescription robot;  // as built
  std::vector<JointDriveTrain> joints;
  PayloadGeometry payload;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  // How an arm of elastic joints is stepped: velocity Verlet (second order in the
  // substep) or semi-implicit Euler (first order: the scheme before issue 13, kept for
  // comparison). An arm with a rigid joint is always stepped by the latter (its armature
  // solve is a velocity-level step).
  enum class Integrator { kVerlet, kSemiImplicitEuler } integrator = Integrator::kVerlet;
  double substep = 1e-4;  // s
  int substeps_per_period = 10;
  int64_t period_ns = 1'000'000;  // control period: the clock's advance per step
  JointArray home{};              // rad: the configured rest pose (the stability guard checks it)

  int dof() const { return static_cast<int>(robot.dof()); }
};

}  // namespace hil::emu
