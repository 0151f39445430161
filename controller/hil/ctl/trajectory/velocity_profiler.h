#pragma once
// The DOB-DPF paper's velocity profiler (eq. 10), per joint:
//   w_o[k] = w_o[k-1] + (w_i[k] - w_i[k-m]) / m
// a moving average of the interpolator's joint velocities over m samples, which turns
// every velocity step into a linear ramp of m samples (the acceleration section).
#include <vector>

#include "hil/model/joint_vector.h"

namespace hil::ctl {

class VelocityProfiler {
 public:
  VelocityProfiler(int joints, int m, double period_s);
  // Starts at rest at q0.
  void reset(const JointVector& q0);
  // Takes the interpolator's target for this sample; returns the profiled target.
  const JointVector& step(const JointVector& q_in);
  const JointVector& velocity() const { return w_out_; }
  int samples() const { return m_; }

 private:
  int m_;
  double period_;
  std::vector<JointVector> w_in_;  // ring of the last m input velocities
  int head_ = 0;
  JointVector q_prev_in_, w_out_, q_out_;
};

}  // namespace hil::ctl
