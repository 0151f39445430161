#pragma once
// Everything about the emulated arm that changes with time, as plain fixed-size data:
// copyable, comparable, and enough to restart the plant bit for bit.
#include <array>
#include <cstdint>

#include "hil/wire/frames.h"

namespace hil::emu {

using JointArray = std::array<double, kMaxJoints>;

struct PlantState {
  JointArray q{};             // link angle, rad
  JointArray qd{};            // link velocity, rad/s
  JointArray qdd{};           // link acceleration of the last substep (as integrated), rad/s^2
  JointArray phi{};           // motor angle / gear ratio, rad (= q for a rigid joint)
  JointArray phid{};          // its velocity
  JointArray motor_torque{};  // actual motor shaft torque after the current loop, N m
  JointArray bristle{};  // motor-side friction's bristle deflection (LuGre z), rad at the joint
  double payload_kg = 0.0;
  int64_t time_ns = 0;
  uint64_t step = 0;
  // What the drive train applies to the link, N m (a joint-torque sensor's reading): the
  // spring's torque at the period's end on an elastic joint; on a rigid joint the motor's
  // through the gear less what its rotor, friction and brake take, over the last substep.
  // An output of the step (nothing reads it back): last, so that a snapshot of an older
  // format is this state without it.
  JointArray joint_torque{};

  bool operator==(const PlantState&) const = default;
};

// What the drives and the outside world apply during one control period.
struct PlantInput {
  JointArray motor_torque_target{};  // N m at the motor shaft
  std::array<bool, kMaxJoints> brake{};
  std::array<double, 3> flange_force{};  // N, world frame (external wrench)
  // Where it acts: -1 at the flange; else at `force_point` (m, that link's URDF frame)
  // on link `force_link` (0-based): a weight hung on a link, a pull over a pulley.
  int force_link = -1;
  std::array<double, 3> force_point{};
};

}  // namespace hil::emu
