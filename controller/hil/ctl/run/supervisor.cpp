#include "hil/ctl/run/supervisor.h"

#include <cmath>
#include <stdexcept>

namespace hil::ctl {

void Supervisor::checkMeasurement(const Measurement& m, const ReferenceSample& ref) {
  // Over the time between the frames: in realtime a late controller skips frames.
  const double dt = std::max(period_, static_cast<double>(m.time_ns - t_prev_) * 1e-9);
  t_prev_ = m.time_ns;
  const JointVector& q = m.q_motor;
  for (int i = 0; i < q.size(); ++i) {
    if (std::abs(q(i) - q_prev_(i)) > max_speed_ * dt) {
      throw SupervisorLimit(
          "joint " + std::to_string(i + 1) + " encoder moved " + std::to_string(q(i) - q_prev_(i)) +
              " rad in " + std::to_string(dt * 1e3) + " ms (" +
              std::to_string(std::abs(q(i) - q_prev_(i)) / dt) +
              " rad/s), beyond limits.max_joint_speed_rad_s = " + std::to_string(max_speed_) +
              " rad/s (an encoder jump?)",
          i + 1);
    }
    if (std::abs(ref.q(i) - q(i)) > max_error_) {
      throw SupervisorLimit(
          "joint " + std::to_string(i + 1) + " following error " + std::to_string(ref.q(i) - q(i)) +
              " rad (reference " + std::to_string(ref.q(i)) + " rad, measured " +
              std::to_string(q(i)) + " rad) beyond limits.max_following_error_rad = " +
              std::to_string(max_error_) + " rad",
          i + 1);
    }
  }
  q_prev_ = q;
}

}  // namespace hil::ctl
