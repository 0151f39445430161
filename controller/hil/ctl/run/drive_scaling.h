#pragma once
// What the drive interface takes for a joint torque, from its handshake: a torque-mode
// drive linear in its rated torque, V = tau / (N * rated) * V_limit within +-V_limit.
#include <cmath>

#include "hil/ctl/model/joint_vector.h"
#include "hil/wire/frames.h"

namespace hil::ctl {

class DriveScaling {
 public:
  explicit DriveScaling(const HandshakeInfo& hs) : hs_(hs) {}
  // The volts for `tau` into `cmd`, and the joint torque the drives will take for them
  // (T_com of the DOB-DPF paper's eq. 1) into `applied`. True if a joint saturated.
  bool toVolts(const JointVector& tau, DriveCommandFrame& cmd, JointVector& applied) const {
    bool saturated = false;
    for (int i = 0; i < tau.size(); ++i) {
      const JointDriveInfo& j = hs_.joints[static_cast<size_t>(i)];
      double v = tau(i) / (j.gear_ratio * j.rated_torque_nm) * j.voltage_limit_v;
      if (std::abs(v) > j.voltage_limit_v) {
        v = std::copysign(j.voltage_limit_v, v);
        saturated = true;
      }
      cmd.voltage[static_cast<size_t>(i)] = v;
      applied(i) = v / j.voltage_limit_v * j.rated_torque_nm * j.gear_ratio;
    }
    return saturated;
  }

 private:
  const HandshakeInfo& hs_;
};

}  // namespace hil::ctl
