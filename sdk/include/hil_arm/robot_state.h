#pragma once
// What a control callback gets each cycle, and what it returns (libfranka's RobotState
// and Torques). Fixed-size: reading and writing them never allocates.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string_view>

#include "hil_arm/types.h"

namespace hil_arm {

//! The drive interface's state at one period, from its feedback.
struct RobotState {
  uint64_t cycle = 0;     //!< states read since the handshake (its own first: 0)
  int64_t time_ns = 0;    //!< the drive interface's clock at this period [ns]
  uint64_t sequence = 0;  //!< the command this state follows (0 before the first)
  JointVector q;  //!< joint angles from the motor encoders: counts / CPR * 2 pi / gear [rad]
  std::array<int64_t, kMaxJoints> encoder_counts{};  //!< at the motors [counts]
  std::array<uint32_t, kMaxJoints> status{};         //!< per joint, status_bit
  uint32_t fault_word = 0;                           //!< latched faults, fault_bit
  std::array<SensorSample, kMaxSensors> sensors{};   //!< in the order of RobotInfo::sensors
  int sensor_count = 0;
  //! The joint torque the drives took for the last command (after their limit) [N m].
  JointVector tau_applied;
  bool saturated = false;           //!< the last command was clipped at a drive's limit
  const RobotInfo* info = nullptr;  //!< the handshake it belongs to (for sensor())

  int dof() const { return static_cast<int>(q.size()); }
  //! The newest sample of the sensor named `name`; throws std::out_of_range if the arm
  //! has none of that name.
  const SensorSample& sensor(std::string_view name) const {
    const int i = info == nullptr ? -1 : info->sensorIndex(name);
    if (i < 0) throw std::out_of_range("no sensor named " + std::string(name));
    return sensors[static_cast<size_t>(i)];
  }
  bool enabled(int joint) const {
    return (status[static_cast<size_t>(joint)] & status_bit::kEnabled) != 0;
  }
};

//! A control callback's answer: a joint torque per joint, or the end of the loop.
struct Torques {
  JointVector tau_nm;     //!< joint-side torque per joint [N m]
  bool finished = false;  //!< the last command of the loop: control() returns after it

  Torques() = default;
  //! `tau` per joint [N m].
  explicit Torques(const JointVector& tau) : tau_nm(tau) {}
  Torques(std::initializer_list<double> tau) : tau_nm(static_cast<Eigen::Index>(tau.size())) {
    Eigen::Index i = 0;
    for (const double t : tau) tau_nm(i++) = t;
  }
  //! The loop's end after this command (its torques are sent, then the drives go off).
  Torques& finish() {
    finished = true;
    return *this;
  }
};

//! A command as the drive interface takes it (after Robot converted the torques).
struct Command {
  uint64_t sequence = 0;
  bool enable = false;
  CommandInterface interface = CommandInterface::kAnalogVoltage;
  //! Per joint, in the drives' unit: [V] analog, [per mille] digital.
  std::array<double, kMaxJoints> setpoint{};
  int joint_count = 0;
};

}  // namespace hil_arm
