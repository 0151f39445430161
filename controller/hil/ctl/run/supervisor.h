#pragma once
// The controller's safety layer around the law: an encoder that moves faster than a
// joint can (a jump) or a gross following error stops the run (SupervisorLimit, with the
// joint; the caller disables the drives first). Latched faults and faulted drives are
// the SDK's to see (hil_arm::DriveFault). It also keeps how far the feedback trails the
// commands.
#include <algorithm>
#include <cstdint>
#include <string>

#include "hil/ctl/control/control_law.h"
#include "hil_arm/errors.h"

namespace hil::ctl {

//! A limit of the controller's own (limits: in its config) stopped the run.
class SupervisorLimit : public hil_arm::ControlException {
 public:
  SupervisorLimit(const std::string& message, int joint)
      : hil_arm::ControlException(message, {.kind = hil_arm::StopKind::kLimit, .joint = joint}) {}
  int joint() const { return reason().joint; }  //!< 1-based
};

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
  // After the period: how far the feedback trails command `sent`.
  void observe(const hil_arm::RobotState& s, uint64_t sent) { lag_.add(sent, s.sequence); }
  const LagFigures& lag() const { return lag_; }

 private:
  double max_speed_, max_error_, period_;
  JointVector q_prev_;
  int64_t t_prev_ = 0;
  LagFigures lag_;
};

}  // namespace hil::ctl
