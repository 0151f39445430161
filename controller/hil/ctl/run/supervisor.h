#pragma once
// The controller's safety layer around the law: an encoder that moves faster than a
// joint can (a jump), a gross following error, a fault word or a faulted drive in the
// feedback stop the run (std::runtime_error with the reason; the caller disables the
// drives first). It also keeps how far the feedback trails the commands.
#include <algorithm>
#include <cstdint>
#include <string>

#include "hil/ctl/control/control_law.h"

namespace hil::ctl {

// Sequence sent - sequence the feedback follows: 0 in lockstep on a clean channel, the
// channel's latency otherwise.
struct LagFigures {
  uint64_t sum = 0, max = 0, cycles = 0;
  void add(uint64_t sent, uint64_t followed) {
    const uint64_t lag = sent > followed ? sent - followed : 0;
    sum += lag;
    max = std::max(max, lag);
    ++cycles;
  }
  double mean() const {
    return cycles ? static_cast<double>(sum) / static_cast<double>(cycles) : 0.0;
  }
};

class Supervisor {
 public:
  Supervisor(double max_joint_speed_rad_s, double max_following_error_rad, double period_s)
      : max_speed_(max_joint_speed_rad_s), max_error_(max_following_error_rad), period_(period_s) {}
  void start(const Measurement& m) {
    q_prev_ = m.q_motor;
    t_prev_ = m.time_ns;
  }
  // Before the law: the encoders against what a joint can do and against the reference.
  void checkMeasurement(const Measurement& m, const ReferenceSample& ref);
  // After the period: the fault word and the drives' status bits.
  void checkFeedback(const DriveFeedbackFrame& fb, uint64_t sent);
  const LagFigures& lag() const { return lag_; }

 private:
  double max_speed_, max_error_, period_;
  JointVector q_prev_;
  int64_t t_prev_ = 0;
  LagFigures lag_;
};

// "fault word 2 (drive fault)"
std::string faultWordText(uint32_t word);
// The command that clears a latched fault word, and when it may.
std::string howToClear(uint32_t word);

}  // namespace hil::ctl
