#pragma once
// The emulated arm's parameters: the as-built robot (nominal URDF plus seeded
// deviations) and, per joint, the drive train of DESIGN.md's plant model. An elastic
// joint:
//
//   motor side (joint units, phi = motor angle / N):
//     B phi'' = N tau_m - tau_s - tau_friction(phi')        B = J_rotor N^2
//   spring (the reducer's compliance):   tau_s = k (phi - q) + c (phi' - q')
//   link side (Bullet btMultiBody):      M(q) q'' + C q' + G(q) = tau_s + tau_ext
//
// A rigid joint (phi = q): the rotor is armature on the joint,
//   (M(q) + B) q'' + C q' + G(q) = N tau_m - tau_friction(q') + tau_ext.
// Beyond its URDF limits every joint meets a unilateral spring-damper end stop.
//
// Immutable once built; the changing part lives in PlantState.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hil/emu/plant/plant_state.h"
#include "hil/robot/robot_description.h"

namespace hil::emu {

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

  double reflectedInertia() const { return rotor_inertia * gear_ratio * gear_ratio; }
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
  double substep = 1e-4;  // s
  int substeps_per_period = 10;
  int64_t period_ns = 1'000'000;  // control period: the clock's advance per step
  JointArray home{};              // rad: the configured rest pose (the stability guard checks it)

  int dof() const { return static_cast<int>(robot.dof()); }
};

}  // namespace hil::emu
