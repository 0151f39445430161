#pragma once
// What the drive interface takes for a joint torque, from its handshake: a torque-mode
// drive linear in its rated torque, analog V = tau / (N rated) V_limit within +-V_limit,
// or digital torque_permille = round(1000 tau / (N rated)) within +-max_torque_permille.
#include <cmath>

#include "hil/model/joint_vector.h"
#include "hil/wire/frames.h"

namespace hil::sdk {

class DriveScaling {
 public:
  explicit DriveScaling(const HandshakeInfo& hs) : hs_(hs) {}
  // The command for `tau` into `cmd`, and the joint torque the drives will take for it
  // (T_com of the DOB-DPF paper's eq. 1) into `applied`. True if a joint saturated.
  bool toCommand(const JointVector& tau, DriveCommandFrame& cmd, JointVector& applied) const {
    cmd.interface = hs_.command_interface;
    bool saturated = false;
    for (int i = 0; i < tau.size(); ++i) {
      const JointDriveInfo& j = hs_.joints[static_cast<size_t>(i)];
      const double full = j.gear_ratio * j.rated_torque_nm;  // joint torque at full scale
      const auto k = static_cast<size_t>(i);
      if (cmd.interface == CommandInterface::kDigitalTorque) {
        const double limit = j.max_torque_permille;
        double p = std::round(tau(i) / full * 1000.0);
        if (!(std::abs(p) <= limit)) {
          p = std::copysign(limit, tau(i));
          saturated = true;
        }
        cmd.torque_permille[k] = static_cast<int32_t>(p);
        applied(i) = p / 1000.0 * full;
        continue;
      }
      double v = tau(i) / (j.gear_ratio * j.rated_torque_nm) * j.voltage_limit_v;
      if (std::abs(v) > j.voltage_limit_v) {
        v = std::copysign(j.voltage_limit_v, v);
        saturated = true;
      }
      cmd.voltage[k] = v;
      applied(i) = v / j.voltage_limit_v * j.rated_torque_nm * j.gear_ratio;
    }
    return saturated;
  }

 private:
  const HandshakeInfo& hs_;
};

}  // namespace hil::sdk
