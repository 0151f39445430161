#pragma once
// The systematic error of an optical tracking field: where the base station's model of
// its sweeps (lens, timing, mounting) departs from the real geometry, every point of the
// field is seen slightly displaced, the same for every tracker. A smooth, seeded,
// low-order warp in the station frame:
//   w(p) = k (A u + B(u, u)),  u = (p - centre) / radius,
// A (3x3, linear) and B (3x6, quadratic) with independent standard normal entries drawn
// from the seed, k set at construction so that the largest |w| over the working ball
// |u| <= 1 (searched on a grid) is the stated peak. Beyond the ball w grows as a
// quadratic does. Zero at the centre: a constant offset is not a distortion, the
// calibration takes it out.
#include <Eigen/Core>
#include <cstdint>

namespace hil::emu {

struct FieldDistortionParams {
  double peak_m = 0.0;    //!< m: largest displacement over the working ball; 0 is off
  double radius_m = 0.5;  //!< m: radius of the working ball
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  //!< m: its centre (robot base frame)
  uint64_t seed = 1;
};

class FieldDistortion {
 public:
  FieldDistortion() = default;  // none
  // `centre` in the frame the points will be given in (the station's).
  FieldDistortion(const FieldDistortionParams& p, const Eigen::Vector3d& centre);
  bool active() const { return active_; }
  // m: the displacement the field adds to the true position `p` (m, station frame).
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const;

 private:
  using Basis = Eigen::Matrix<double, 9, 1>;
  static Basis basis(const Eigen::Vector3d& u);
  bool active_ = false;
  Eigen::Matrix<double, 3, 9> coefficients_ = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double inv_radius_ = 1.0;
};

}  // namespace hil::emu
