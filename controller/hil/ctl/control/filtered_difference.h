#pragma once
// A measured signal's rate: its backward difference over the control period, optionally
// through a first-order low-pass (alpha = 1 - exp(-2 pi fc T)); how every law here gets
// its velocities from encoder angles or their forward kinematics.
#include <cmath>

namespace hil::ctl {

template <class Vector>
class FilteredDifference {
 public:
  // filter_hz 0: the raw backward difference.
  FilteredDifference(double filter_hz, double period_s)
      : period_(period_s),
        alpha_(filter_hz > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * filter_hz * period_s) : 1.0) {}
  // At rest at x.
  void reset(const Vector& x) {
    previous_ = x;
    rate_ = x;
    rate_.setZero();
  }
  const Vector& update(const Vector& x) {
    rate_ += alpha_ * ((x - previous_) / period_ - rate_);
    previous_ = x;
    return rate_;
  }
  const Vector& rate() const { return rate_; }

 private:
  double period_, alpha_;
  Vector previous_, rate_;
};

}  // namespace hil::ctl
