#pragma once
// A second-order digital filter on any Eigen vector, y[n] = b0 x[n] + b1 x[n-1] +
// b2 x[n-2] - a1 y[n-1] - a2 y[n-2] per component: the controller's joint vectors and
// accelerations in the cycle, the client's positions offline. It starts at rest at a
// given input (so that a signal with an offset, gravity in an accelerometer say, gives no
// start-up transient). The 2nd-order Butterworth low-pass by the bilinear transform with
// pre-warping is the ABDOB paper's eq. 16 (fc = 2 Hz at fs = 100 Hz) at full precision.
#include <cmath>

namespace hil {

struct BiquadCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;  // a0 = 1
  double dcGain() const { return (b0 + b1 + b2) / (1.0 + a1 + a2); }
};

// K = tan(pi fc T): b = K^2 (1, 2, 1) / d, a1 = 2 (K^2 - 1) / d, a2 = (1 - sqrt2 K + K^2) / d,
// d = 1 + sqrt2 K + K^2.
inline BiquadCoefficients butterworthLowPass(double cutoff_hz, double period_s) {
  const double k = std::tan(M_PI * cutoff_hz * period_s);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm;
  return {b0, 2.0 * b0, b0, -(2.0 * (1.0 - k * k) * norm),
          (1.0 - std::sqrt(2.0) * k + k * k) * norm};
}

template <class Vector>
class Biquad {
 public:
  // At rest at `initial`, which also fixes the vector's size.
  Biquad(const BiquadCoefficients& c, const Vector& initial) : c_(c) { reset(initial); }
  // The state as if x had always been the input.
  void reset(const Vector& x) {
    x1_ = x2_ = x;
    y1_ = y2_ = y_ = c_.dcGain() * x;
  }
  const Vector& step(const Vector& x) {
    y_ = c_.b0 * x + c_.b1 * x1_ + c_.b2 * x2_ - c_.a1 * y1_ - c_.a2 * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y_;
    return y_;
  }
  const BiquadCoefficients& coefficients() const { return c_; }

 private:
  BiquadCoefficients c_;
  Vector x1_, x2_, y1_, y2_, y_;
};

}  // namespace hil
