#pragma once
// What the session channel's replies say, as plain types: the daemon fills them in its
// domain, the session client returns them; hil.v3 (session.proto) stays behind
// session_convert.h and request_convert.h, as the drive frames stay behind the drive codec.
// The requests, and the replies as one type, are in session_requests.h.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"
#include "hil_arm/session_types.h"

namespace hil {

// The daemon's status and its event log, and a recording's state: the SDK's types
// (hil_arm/session_types.h), which hil_arm::Session returns.
using DaemonStatus = hil_arm::Status;
using ServerEvent = hil_arm::ServerEvent;
using EventPage = hil_arm::EventPage;
using RecordingState = hil_arm::RecordingState;
static_assert(kErrorCodeCount == hil_arm::kErrorCodes);

// One period of ground truth (for evaluation only).
struct TruthState {
  uint64_t step = 0;
  int64_t time_ns = 0;
  std::vector<double> link_position_rad, motor_position_rad;
  Eigen::Vector3d flange_position_m = Eigen::Vector3d::Zero();  // robot base frame
};

struct TruthPage {
  std::vector<TruthState> samples;
  uint64_t next_step = 0;                          // ask from here next time
  uint64_t oldest_available = 0;                   // the oldest step still stored
  bool more = false;                               // samples from next_step on are stored already
  std::vector<double> joint_stiffness_nm_per_rad;  // the unit as built
};

// The emulated unit a daemon serves after a load_scenario.
struct ScenarioInfo {
  std::string emulator_config_path;
  std::string robot;
  uint32_t joints = 0;
};

}  // namespace hil
