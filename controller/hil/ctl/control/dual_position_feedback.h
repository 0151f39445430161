#pragma once
// The DPF law of the DOB-DPF paper (eq. 2):
//   x_in = x_ref - x_int + 1 / (tau s + 1) (x_int - x_ext)
// The position loop's input is the internal following error plus the low-passed gap
// between the internal and the external position: a large tau gives the semi-closed
// loop, a small tau the fully closed loop. This class is the filtered gap; the external
// position comes from a sensor or, in DOB-DPF, from the DOB (x_ext = x_int - T_d / k).
#include <cmath>

#include "hil/model/joint_vector.h"

namespace hil::ctl {

class DualPositionFeedback {
 public:
  DualPositionFeedback(int joints, double tau_s, double period_s)
      : alpha_(1.0 - std::exp(-period_s / tau_s)), gap_(JointVector::Zero(joints)) {}
  void reset(const JointVector& gap) { gap_ = gap; }
  // `internal_minus_external`: x_int - x_ext this period. Returns the filtered gap.
  const JointVector& update(const JointVector& internal_minus_external) {
    gap_ += alpha_ * (internal_minus_external - gap_);
    return gap_;
  }
  const JointVector& gap() const { return gap_; }

 private:
  double alpha_;
  JointVector gap_;
};

}  // namespace hil::ctl
