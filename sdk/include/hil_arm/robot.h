#pragma once
// hil-arm's drive SDK: a controller of your own against hil-emulator or a real arm behind
// hil-bridge, over ipc://, tcp:// (with CURVE) or shm://, the same code lockstep or
// realtime (docs/SDK.md). The model is libfranka's Robot:
//
//   hil_arm::Robot robot("ipc:///tmp/hil-drive");
//   robot.control([&](const hil_arm::RobotState& s, double period_s) {
//     return hil_arm::Torques(kp * (q_goal - s.q) - kd * velocity(s));
//   });
//
// Any exception out of the callback, a lost feedback, a latched fault or a stop signal
// disables the drives and ends the lease before it reaches the caller. A Robot belongs to
// one thread.
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "hil_arm/errors.h"
#include "hil_arm/robot_state.h"
#include "hil_arm/types.h"

namespace hil_arm {

struct ConnectOptions {
  //! Shown to the drive interface and to a controller it refuses; empty:
  //! "hil-arm@HOST:PID".
  std::string name;
  //! The handshake's and every feedback's timeout [ms].
  std::chrono::milliseconds timeout{1000};
  //! CURVE (tcp:// off loopback): this client's key pair and the server's public key
  //! (hilctl keygen). Both or neither.
  std::string curve_key_file;
  std::string server_key_file;
};

class Robot {
 public:
  //! Connects to `endpoint` and shakes hands: the lease is this Robot's. A refusal by
  //! another controller's lease is retried within the timeout (its Goodbye may be on its
  //! way). Throws LeaseHeld, IncompatibleVersion, WrongChannel, HandshakeTimeout,
  //! CurveRefused or NetworkException.
  explicit Robot(const std::string& endpoint, const ConnectOptions& options = {});
  //! Drives off and the lease released, if stop() has not done it.
  ~Robot();
  Robot(Robot&&) noexcept;
  Robot& operator=(Robot&&) noexcept;

  //! What the handshake said: joints, sensors, period, timing mode, latched faults.
  const RobotInfo& info() const;

  //! The loop: every period the newest state to `callback`, its torques to the drives,
  //! until it returns Torques::finish() (sent, then the drives off) or throws. Returns
  //! the number of cycles. `period_s` is the control period [s]. Latched faults stop it
  //! (DriveFault); call resetFaults() first to clear those of an earlier run.
  using Callback = std::function<Torques(const RobotState& state, double period_s)>;
  uint64_t control(const Callback& callback);

  //! The newest state (before the first command: the one that came with the handshake).
  const RobotState& read() const;
  //! One cycle for code that owns its loop: send(torques), then receive().
  const RobotState& step(const Torques& torques);
  //! The command for `torques` [N m], converted to the drives' unit (volts or per mille)
  //! within their limit; enables the drives.
  void send(const Torques& torques);
  //! Waits for the next state (in realtime: the newest, older ones skipped). Throws
  //! FeedbackLost, ConnectionClosed, CommandRefused, DriveFault, Interrupted.
  const RobotState& receive();
  //! One cycle with the drives disabled (zero torque): waiting before the loop, for a
  //! sensor's first sample say. Returns the next state.
  const RobotState& stepDisabled();
  //! The last command sent, as the drives took it.
  const Command& lastCommand() const;
  //! Clears latched faults whose cause is gone (a fault reset, drives disabled); throws
  //! DriveFault naming what stays latched.
  void resetFaults();
  //! Drives off and Goodbye: the lease ends now. Idempotent; the Robot is done after it.
  void stop() noexcept;

  struct Impl;
  explicit Robot(std::unique_ptr<Impl> impl);  //!< for the SDK's own tests

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil_arm
