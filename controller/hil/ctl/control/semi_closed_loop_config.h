#pragma once
// The config the laws built on the semi-closed loop share: per-joint gains and the
// controller's figures for stiffness and rotor inertia (`joints:`), the feedforward
// switches, the velocity filter, and the stiffness an identification found.
#include <string>
#include <vector>

#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/model/rigid_body_model.h"
#include "hil/util/yaml_reader.h"

namespace hil::ctl {

struct SemiClosedLoopConfig {
  std::vector<JointGains> gains;
  SemiClosedLoopOptions options;
};

// The top-level keys it reads.
inline const std::vector<std::string> kSemiClosedLoopKeys{
    "joints", "feedforward", "velocity_filter_hz", "identified_stiffness"};

SemiClosedLoopConfig readSemiClosedLoop(const YamlReader& root, size_t joints);

// Where the links are when the encoders read q_motor: under self-weight they hang G/k
// below the motors (the estimate the feedforward uses), or at q_motor without it.
JointVector deflectedLinkAngles(const RigidBodyModel& model, const SemiClosedLoopConfig& c,
                                const JointVector& q_motor);

// The gear ratios the drive interface reported, one per joint.
std::vector<double> gearRatios(const HandshakeInfo& drive);

}  // namespace hil::ctl
