#include "hil/emu/sensors/field_distortion.h"

#include <algorithm>
#include <stdexcept>

#include "hil/util/rng.h"

namespace hil::emu {

namespace {

// Grid points per axis over [-1, 1]^3 when searching the largest warp: between them a
// quadratic of unit size exceeds the grid's maximum by well under 1 %.
constexpr int kGrid = 41;

}  // namespace

FieldDistortion::Basis FieldDistortion::basis(const Eigen::Vector3d& u) {
  Basis b;
  b << u.x(), u.y(), u.z(), u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), u.x() * u.y(),
      u.x() * u.z(), u.y() * u.z();
  return b;
}

FieldDistortion::FieldDistortion(const FieldDistortionParams& p, const Eigen::Vector3d& centre)
    : active_(p.peak_m > 0.0), centre_(centre), inv_radius_(1.0 / p.radius_m) {
  if (!active_) return;
  if (!(p.radius_m > 0.0)) throw std::invalid_argument("distortion radius must be > 0");
  Rng rng(p.seed);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 9; ++k) coefficients_(i, k) = rng.normal();
  }
  double largest = 0.0;
  for (int a = 0; a < kGrid; ++a) {
    for (int b = 0; b < kGrid; ++b) {
      for (int c = 0; c < kGrid; ++c) {
        Eigen::Vector3d u(a, b, c);
        u = u * (2.0 / (kGrid - 1)) - Eigen::Vector3d::Ones();
        // Points outside the ball are pulled onto its surface, so the surface is searched
        // as finely as the inside.
        if (u.norm() > 1.0) u.normalize();
        largest = std::max(largest, (coefficients_ * basis(u)).norm());
      }
    }
  }
  coefficients_ *= p.peak_m / largest;
}

Eigen::Vector3d FieldDistortion::operator()(const Eigen::Vector3d& p) const {
  if (!active_) return Eigen::Vector3d::Zero();
  return coefficients_ * basis((p - centre_) * inv_radius_);
}

}  // namespace hil::emu
