#include "hil/emu/config/as_built.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "hil/util/rng.h"

namespace hil::emu {

namespace {

// Each principal moment by its own factor (a diagonal tensor: each diagonal term, in
// order, as the deviations were always drawn); the axes stay.
void scaleInertia(Eigen::Matrix3d& inertia, double f0, double f1, double f2) {
  const Eigen::Vector3d f(f0, f1, f2);
  if (inertia.isDiagonal(0.0)) {
    for (int k = 0; k < 3; ++k) inertia(k, k) *= f[k];
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(inertia);
  inertia = e.eigenvectors() * (e.eigenvalues().cwiseProduct(f)).asDiagonal() *
            e.eigenvectors().transpose();
}

// The joint frames as machined: origin moved, frame turned about the axis (its zero)
// and tilted about two directions across it.
void perturbGeometry(RobotDescription& robot, const AsBuiltSpread& s, Rng& rng) {
  for (auto& j : robot.joints) {
    Eigen::Vector3d shift;
    for (int k = 0; k < 3; ++k) shift[k] = s.joint_origin_m * rng.normal();
    const Eigen::Vector3d u = j.axis.unitOrthogonal(), v = j.axis.cross(u);
    const double tilt_u = s.axis_tilt_rad * rng.normal(), tilt_v = s.axis_tilt_rad * rng.normal();
    const double zero = s.joint_offset_rad * rng.normal();
    j.origin.translation() += shift;
    j.origin.linear() =
        j.origin.linear() * (Eigen::AngleAxisd(tilt_u, u) * Eigen::AngleAxisd(tilt_v, v) *
                             Eigen::AngleAxisd(zero, j.axis))
                                .toRotationMatrix();
  }
}

// Where in their period the drive trains' periodic errors start.
void drawPhases(std::vector<JointDriveTrain>& joints, Rng& rng) {
  for (auto& j : joints) {
    for (Harmonic& h : j.errors.transmission) h.phase = 2.0 * M_PI * rng.uniform();
    j.errors.cogging.phase = 2.0 * M_PI * rng.uniform();
    j.errors.ripple.phase = 2.0 * M_PI * rng.uniform();
  }
}

}  // namespace

AsBuilt applyAsBuilt(const EmulatorConfig& c) {
  AsBuilt a{c.plant, c.drives, c.encoders};
  const AsBuiltSpread& s = c.as_built;
  Rng rng(s.seed);
  // Relative factors are kept positive: a 3-sigma draw must not make a mass negative.
  auto factor = [&](double rel) { return std::max(0.5, 1.0 + rel * rng.normal()); };
  for (auto& link : a.plant.robot.links) {
    link.mass *= factor(s.mass_rel);
    for (int k = 0; k < 3; ++k) link.com[k] += s.com_m * rng.normal();
    const double f0 = factor(s.inertia_rel), f1 = factor(s.inertia_rel);  // in this order
    scaleInertia(link.inertia, f0, f1, factor(s.inertia_rel));
  }
  for (size_t i = 0; i < a.plant.joints.size(); ++i) {
    auto& j = a.plant.joints[i];
    j.stiffness *= factor(s.stiffness_rel);
    j.coulomb_friction *= factor(s.friction_rel);
    j.viscous_friction *= factor(s.friction_rel);
    a.encoders[i].offset_rad = s.encoder_offset_rad * rng.normal();
    a.drives[i].gain = factor(s.drive_gain_rel);
    a.drives[i].offset_v = s.drive_offset_v * rng.normal();
  }
  // A stream of its own, so that the draws above stay what they were.
  Rng geometry(s.seed ^ 0x6765'6f6d'6574'7279ull);
  perturbGeometry(a.plant.robot, s, geometry);
  drawPhases(a.plant.joints, geometry);
  // The encoder discs' error phases, mounted as they came: a stream of their own, so
  // that the deviations above are drawn as they always were.
  Rng phases(s.seed ^ 0x656e636f64657273ull);
  for (EncoderParams& e : a.encoders) {
    e.eccentricity_phase_rad = 2.0 * M_PI * phases.uniform();
    for (double& p : e.interpolation_phase_rad) p = 2.0 * M_PI * phases.uniform();
  }
  return a;
}

}  // namespace hil::emu
