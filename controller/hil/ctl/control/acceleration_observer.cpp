#include "hil/ctl/control/acceleration_observer.h"

namespace hil::ctl {

AccelerationObserver::AccelerationObserver(Form form, const BiquadCoefficients& filter,
                                           double nominal_mass_kg, int joints)
    : form_(form),
      mass_(nominal_mass_kg),
      filter_(filter, JointVector::Zero(form == Form::kQ ? joints : 3)),
      input_(JointVector::Zero(form == Form::kQ ? joints : 3)),
      estimate_(JointVector::Zero(joints)) {}

void AccelerationObserver::reset(const Eigen::Vector3d& a, const TranslationJacobian& j) {
  if (form_ == Form::kQ) {
    input_ = mass_ * (j.transpose() * a);  // tau_bar(-1) = 0: the drives were off
  } else {
    input_ = a;
  }
  filter_.reset(input_);
  estimate_.setZero(j.cols());
}

const JointVector& AccelerationObserver::update(const Eigen::Vector3d& a,
                                                const TranslationJacobian& j,
                                                const JointVector& torque_applied) {
  if (form_ == Form::kQ) {
    input_ = mass_ * (j.transpose() * a) - torque_applied;
    estimate_ = filter_.step(input_);
  } else {
    input_ = a;
    const JointVector& a_f = filter_.step(input_);
    estimate_ = mass_ * (j.transpose() * a_f.head<3>()) - torque_applied;
  }
  return estimate_;
}

}  // namespace hil::ctl
