#pragma once
// The ABDOB paper's Cartesian PD without a model (eqs. 8-9 with M* = I, H* = 0):
// F = Kp e + Kd e', e = x_d - x, x the forward kinematics of the encoder angles and x'
// its backward difference (optionally low-passed), x_d' the reference's analytic
// velocity; no acceleration feedforward. The flange's translational Jacobian comes with
// it, for tau = J^T F.
#include <Eigen/Core>

#include "hil/ctl/control/filtered_difference.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/model/rigid_body_model.h"
#include "hil/util/yaml_reader.h"

namespace hil::ctl {

struct CartesianPdConfig {
  Eigen::Vector3d kp = Eigen::Vector3d::Zero();  // N/m, base-frame axes
  Eigen::Vector3d kd = Eigen::Vector3d::Zero();  // N s/m
  double velocity_filter_hz = 0.0;               // 0: the raw backward difference
};

class CartesianPd {
 public:
  CartesianPd(const CartesianPdConfig& config, const RigidBodyModel& model, double period_s);
  // At rest at q: position() and jacobian() there.
  void reset(const JointVector& q);
  // The force for this period; also computes position() and jacobian() at q.
  const Eigen::Vector3d& force(const JointVector& q, const ReferenceSample& ref);
  const TranslationJacobian& jacobian() const { return jacobian_; }
  const Eigen::Vector3d& position() const { return x_; }

 private:
  CartesianPdConfig config_;
  const RigidBodyModel& model_;
  FilteredDifference<Eigen::Vector3d> velocity_;
  FlangeJacobian full_;
  TranslationJacobian jacobian_;
  Eigen::Vector3d x_, force_;
};

// The `cartesian_pd:` block (kp_n_per_m, kd_ns_per_m, velocity_filter_hz).
CartesianPdConfig readCartesianPd(const YamlReader& block);

}  // namespace hil::ctl
