#pragma once
// What a hil_arm::Robot is made of: a drive link (ZeroMQ, shm://, or a test's fake), the
// handshake, and the state and command of the cycle, all fixed-size after the handshake.
// The SDK's private side, for its own tests and for programs of the project built on it.
#include <chrono>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "hil/sdk/drive_link.h"
#include "hil/sdk/drive_scaling.h"
#include "hil_arm/robot.h"

namespace hil_arm {

struct Robot::Impl {
  //! Connects `drive` as `name`: its handshake, then the first feedback.
  void connect(std::unique_ptr<hil::sdk::DriveLink> drive, const std::string& name,
               std::chrono::milliseconds wait);

  void fill();  // state_ from frame_
  void checkFaults() const;
  void sendFrame();
  [[noreturn]] void fail(const hil::WireError& error);
  const RobotState& awaitState();
  const RobotState& stepDisabled(bool fault_reset);

  zmq::context_t ctx{1};  // for a ZeroMQ link (made before it, closed after it)
  std::unique_ptr<hil::sdk::DriveLink> link;
  std::chrono::milliseconds timeout;
  RobotInfo info;
  hil::sdk::DriveScaling scaling{info};
  hil::DriveFeedbackFrame frame;
  hil::DriveCommandFrame command;
  Command last;
  RobotState state;
  uint64_t sequence = 0, states = 0;
  bool stopped = false;
  hil::WireError error;
};

}  // namespace hil_arm

namespace hil::sdk {

//! A Robot over `link` (a test's fake, an in-process core).
hil_arm::Robot connectRobot(std::unique_ptr<DriveLink> link, const std::string& name,
                            std::chrono::milliseconds timeout);
//! "PROGRAM@HOST:PID": unique among the controllers of a drive interface.
std::string defaultClientName(const std::string& program);

}  // namespace hil::sdk
