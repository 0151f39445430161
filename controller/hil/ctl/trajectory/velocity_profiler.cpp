#include "hil/ctl/trajectory/velocity_profiler.h"

#include <stdexcept>

namespace hil::ctl {

VelocityProfiler::VelocityProfiler(int joints, int m, double period_s)
    : m_(m), period_(period_s), w_in_(static_cast<size_t>(m), JointVector::Zero(joints)) {
  if (m < 1) throw std::invalid_argument("velocity profiler needs m >= 1");
  reset(JointVector::Zero(joints));
}

void VelocityProfiler::reset(const JointVector& q0) {
  for (auto& w : w_in_) w.setZero(q0.size());
  head_ = 0;
  q_prev_in_ = q0;
  q_out_ = q0;
  w_out_.setZero(q0.size());
}

const JointVector& VelocityProfiler::step(const JointVector& q_in) {
  const JointVector w_in = (q_in - q_prev_in_) / period_;
  q_prev_in_ = q_in;
  JointVector& oldest = w_in_[static_cast<size_t>(head_)];  // w_i[k - m]
  w_out_ += (w_in - oldest) / static_cast<double>(m_);
  oldest = w_in;
  head_ = (head_ + 1) % m_;
  q_out_ += w_out_ * period_;
  return q_out_;
}

}  // namespace hil::ctl
