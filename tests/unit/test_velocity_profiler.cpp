// The velocity profiler against the DOB-DPF paper's eq. 10.
#include <gtest/gtest.h>

#include <deque>

#include "hil/ctl/trajectory/velocity_profiler.h"
#include "hil/util/rng.h"

namespace hil::ctl {
namespace {

TEST(VelocityProfiler, FollowsEquation10SampleBySample) {
  const int m = 25;
  const double T = 1e-3;
  VelocityProfiler p(2, m, T);
  JointVector q0(2);
  q0 << 0.1, -0.2;
  p.reset(q0);
  // Reference implementation of eq. 10, written out literally.
  std::deque<Eigen::Vector2d> w_in(m, Eigen::Vector2d::Zero());
  Eigen::Vector2d w_out = Eigen::Vector2d::Zero(), q_prev(0.1, -0.2), q_out = q_prev;
  Rng rng(4);
  JointVector q = q0;
  for (int k = 0; k < 2000; ++k) {
    q(0) += 1e-3 * (rng.uniform() - 0.3);
    q(1) += (k < 1000 ? 2e-3 : 0.0);
    const Eigen::Vector2d wi = (Eigen::Vector2d(q(0), q(1)) - q_prev) / T;
    q_prev = Eigen::Vector2d(q(0), q(1));
    w_out += (wi - w_in.front()) / m;  // w_o[k] = w_o[k-1] + (w_i[k] - w_i[k-m]) / m
    w_in.pop_front();
    w_in.push_back(wi);
    q_out += w_out * T;
    const JointVector& out = p.step(q);
    ASSERT_NEAR(out(0), q_out(0), 1e-12);
    ASSERT_NEAR(out(1), q_out(1), 1e-12);
    ASSERT_NEAR(p.velocity()(1), w_out(1), 1e-9);
  }
}

TEST(VelocityProfiler, AVelocityStepBecomesALinearRampOfMSamples) {
  const int m = 50;
  const double T = 1e-3, v = 0.5;
  VelocityProfiler p(1, m, T);
  p.reset(JointVector::Zero(1));
  JointVector q = JointVector::Zero(1);
  for (int k = 1; k <= 3 * m; ++k) {
    q(0) += v * T;
    p.step(q);
    const double expected = v * std::min(1.0, static_cast<double>(k) / m);
    EXPECT_NEAR(p.velocity()(0), expected, 1e-9) << "sample " << k;
  }
  // After the ramp the output lags the input by (m - 1) / 2 samples.
  const JointVector next = q + JointVector::Constant(1, v * T);
  EXPECT_NEAR(next(0) - p.step(next)(0), v * T * (m - 1) / 2.0, 1e-9);
}

}  // namespace
}  // namespace hil::ctl
