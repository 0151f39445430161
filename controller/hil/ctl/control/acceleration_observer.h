#pragma once
// The ABDOB paper's disturbance observer (seed 002, section 2.3, eqs. 10-13) in joint
// space: the torque the measured acceleration says the arm got, tau_hat = J^T M* X'' (M*
// the nominal Cartesian mass, a scalar times I), against the torque the drives applied last period,
// tau_bar(k-1) (after saturation: the estimate then doubles as anti-windup). The
// algebraic loop of eq. 10 is broken by that one period. Two forms (our choice; the
// paper's conclusion, section 5, lists a Q filter as future work):
//   Q (default):  D_hat(k) = Q{ J^T M* X''(k) - tau_bar(k-1) }
//   literal:      D_hat(k) = J^T M* LPF{X''}(k) - tau_bar(k-1)
// Q and LPF are the same filter (eq. 16). On a mass M with g = M*/M the literal form is an
// integrator (time-delay control), stable only for g < 0.163; the Q form to g < 12.8 (our
// own analysis, not the paper's).
#include <Eigen/Core>

#include "hil/model/rigid_body_model.h"
#include "hil/util/biquad.h"

namespace hil::ctl {

class AccelerationObserver {
 public:
  enum class Form { kQ, kLiteral };
  AccelerationObserver(Form form, const BiquadCoefficients& filter, double nominal_mass_kg,
                       int joints);
  // The filter at rest at the first sample (X'' in the base frame, gravity removed).
  void reset(const Eigen::Vector3d& acceleration, const TranslationJacobian& j);
  // D_hat for this period; allocates nothing.
  const JointVector& update(const Eigen::Vector3d& acceleration, const TranslationJacobian& j,
                            const JointVector& torque_applied);
  const JointVector& estimate() const { return estimate_; }

 private:
  Form form_;
  double mass_;
  Biquad<JointVector> filter_;
  JointVector input_, estimate_;
};

}  // namespace hil::ctl
