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
      throw std::runtime_error(
          "joint " + std::to_string(i + 1) + " encoder moved " + std::to_string(q(i) - q_prev_(i)) +
          " rad in " + std::to_string(dt * 1e3) + " ms (" +
          std::to_string(std::abs(q(i) - q_prev_(i)) / dt) +
          " rad/s), beyond limits.max_joint_speed_rad_s = " + std::to_string(max_speed_) +
          " rad/s (an encoder jump?)");
    }
    if (std::abs(ref.q(i) - q(i)) > max_error_) {
      throw std::runtime_error(
          "joint " + std::to_string(i + 1) + " following error " + std::to_string(ref.q(i) - q(i)) +
          " rad (reference " + std::to_string(ref.q(i)) + " rad, measured " + std::to_string(q(i)) +
          " rad) beyond limits.max_following_error_rad = " + std::to_string(max_error_) + " rad");
    }
  }
  q_prev_ = q;
}

void Supervisor::checkFeedback(const DriveFeedbackFrame& fb, uint64_t sent) {
  lag_.add(sent, fb.sequence);
  if (fb.fault_word != 0) {
    throw std::runtime_error("the drive interface reports " + faultWordText(fb.fault_word) +
                             ", latched: " + howToClear(fb.fault_word));
  }
  for (int i = 0; i < fb.joint_count; ++i) {
    const uint32_t status = fb.status[static_cast<size_t>(i)];
    if (status & (status_bit::kWatchdog | status_bit::kFault | status_bit::kEstop)) {
      throw std::runtime_error("drive " + std::to_string(i + 1) + " reports a fault (status " +
                               std::to_string(status) + ")");
    }
  }
}

std::string howToClear(uint32_t w) {
  const std::string cause =
      w & fault_bit::kEstop ? "the e-stop is released (its window passed)" : "its cause is gone";
  return "once " + cause +
         ", `hil-controller --fault-reset` clears it; `hilctl reset` starts the testbed anew "
         "without latches";
}

std::string faultWordText(uint32_t w) {
  std::string s;
  if (w & fault_bit::kWatchdog) s += "watchdog, ";
  if (w & fault_bit::kDriveFault) s += "drive fault, ";
  if (w & fault_bit::kEstop) s += "emergency stop, ";
  return "fault word " + std::to_string(w) + " (" + (s.empty() ? "?" : s.substr(0, s.size() - 2)) +
         ")";
}

}  // namespace hil::ctl
