#include "hil/ctl/control/semi_closed_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hil::ctl {

SemiClosedLoop::SemiClosedLoop(const RigidBodyModel& model, std::vector<JointGains> gains,
                               std::vector<double> gear_ratios, SemiClosedLoopOptions options,
                               double period_s)
    : model_(model),
      gains_(std::move(gains)),
      gear_(std::move(gear_ratios)),
      opt_(options),
      period_(period_s) {
  const auto n = static_cast<size_t>(model.dof());
  if (gains_.size() != n || gear_.size() != n) throw std::invalid_argument("gains per joint");
  // First-order low-pass on the differentiated encoder position.
  const double wc = 2.0 * M_PI * opt_.velocity_filter_hz;
  filter_alpha_ = 1.0 - std::exp(-wc * period_);
  reset(JointVector::Zero(model.dof()));
}

void SemiClosedLoop::reset(const JointVector& q_motor) {
  q_prev_ = q_motor;
  velocity_.setZero(q_motor.size());
  integrator_.setZero(q_motor.size());
  torque_.setZero(q_motor.size());
}

const JointVector& SemiClosedLoop::update(const JointReference& ref, const JointVector& q_m,
                                          const JointVector* position_correction) {
  const int n = model_.dof();
  const JointVector raw_velocity = (q_m - q_prev_) / period_;
  q_prev_ = q_m;
  velocity_ += filter_alpha_ * (raw_velocity - velocity_);

  const JointVector gravity = model_.gravityTorque(*ref.q);
  const JointVector ff =
      opt_.dynamics_feedforward ? model_.inverseDynamics(*ref.q, *ref.qd, *ref.qdd) : gravity;
  for (int i = 0; i < n; ++i) {
    const JointGains& g = gains_[static_cast<size_t>(i)];
    const double gear = gear_[static_cast<size_t>(i)];
    // Motor-side target: where the motor must stand so that the link, wound up by its
    // own weight, ends at the reference.
    const double q_target =
        (*ref.q)(i) + (opt_.deflection_compensation ? gravity(i) / g.stiffness : 0.0);
    const double x_in = q_target - q_m(i) + (position_correction ? (*position_correction)(i) : 0.0);
    const double w_cmd = g.kp * x_in + (opt_.velocity_feedforward ? (*ref.qd)(i) : 0.0);
    const double e_v = w_cmd - velocity_(i);
    integrator_(i) =
        std::clamp(integrator_(i) + g.ki * e_v * period_, -g.integrator_limit, g.integrator_limit);
    const double rotor_ff = g.rotor_inertia * gear * gear * (*ref.qdd)(i);
    torque_(i) = g.kv * e_v + integrator_(i) + ff(i) + (opt_.dynamics_feedforward ? rotor_ff : 0.0);
  }
  return torque_;
}

}  // namespace hil::ctl
