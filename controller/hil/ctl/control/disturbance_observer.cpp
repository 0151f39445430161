#include "hil/ctl/control/disturbance_observer.h"

#include <stdexcept>

namespace hil::ctl {

DisturbanceObserver::DisturbanceObserver(const RigidBodyModel& model,
                                         std::vector<double> reflected_rotor_inertia,
                                         double q_cutoff_hz, double period_s)
    : model_(model),
      rotor_(std::move(reflected_rotor_inertia)),
      period_(period_s),
      q_filter_(butterworthLowPass(q_cutoff_hz, period_s), JointVector::Zero(model.dof())) {
  if (rotor_.size() != static_cast<size_t>(model.dof())) {
    throw std::invalid_argument("DOB: one rotor inertia per joint");
  }
  reset(JointVector::Zero(model.dof()));
}

void DisturbanceObserver::reset(const JointVector& q) {
  q1_ = q2_ = q;
  previous_command_.setZero(q.size());
  estimate_.setZero(q.size());
  q_filter_.reset(estimate_);
}

const JointVector& DisturbanceObserver::update(const JointVector& torque_command,
                                               const JointVector& q) {
  // Central differences about the previous sample k-1. Around it act the command of
  // period k-2 -> k-1 and `torque_command` (k-1 -> k): their mean is the torque there.
  const JointVector qd = (q - q2_) / (2.0 * period_);
  const JointVector qdd = (q - 2.0 * q1_ + q2_) / (period_ * period_);
  JointVector raw =
      0.5 * (torque_command + previous_command_) - model_.inverseDynamics(q1_, qd, qdd);
  for (int i = 0; i < raw.size(); ++i) raw(i) -= rotor_[static_cast<size_t>(i)] * qdd(i);
  estimate_ = q_filter_.step(raw);
  q2_ = q1_;
  q1_ = q;
  previous_command_ = torque_command;
  return estimate_;
}

}  // namespace hil::ctl
