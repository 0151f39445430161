#pragma once
// The handshake of a one-joint drive interface, for the controller's unit tests.
#include "hil/wire/frames.h"

namespace hil::ctl {

// One joint, gear 10, 2 N m rated at 10 V, 4096 counts per motor turn, 1 ms.
inline HandshakeInfo oneJoint() {
  HandshakeInfo h;
  h.robot_name = "fake";
  h.joints.push_back({"j1", 4096, 10.0, 2.0, 10.0});
  h.control_period_ns = 1'000'000;
  return h;
}

}  // namespace hil::ctl
