#pragma once
// A second-order Butterworth low-pass, discretized by the bilinear transform with
// pre-warping (the same design as the ABDOB paper's eq. 16), on any Eigen vector: the
// controller's joint vectors in the cycle, the client's positions offline.
#include <cmath>

namespace hil {

template <class Vector>
class ButterworthLowPass {
 public:
  // Starts in steady state at `initial`, which also fixes the vector's size.
  ButterworthLowPass(const Vector& initial, double cutoff_hz, double period_s) {
    const double k = std::tan(M_PI * cutoff_hz * period_s);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
    b0_ = k * k * norm;
    b1_ = 2.0 * b0_;
    b2_ = b0_;
    a1_ = 2.0 * (1.0 - k * k) * norm;  // y[n] = b x + a1 y[n-1] + a2 y[n-2]
    a2_ = -(1.0 - std::sqrt(2.0) * k + k * k) * norm;
    reset(initial);
  }
  void reset(const Vector& x) { x1_ = x2_ = y1_ = y2_ = y_ = x; }
  const Vector& step(const Vector& x) {
    y_ = b0_ * x + b1_ * x1_ + b2_ * x2_ + a1_ * y1_ + a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y_;
    return y_;
  }
  double b0() const { return b0_; }
  double a1() const { return a1_; }
  double a2() const { return a2_; }

 private:
  double b0_, b1_, b2_, a1_, a2_;
  Vector x1_, x2_, y1_, y2_, y_;
};

}  // namespace hil
