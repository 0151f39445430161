// The ABDOB paper's observer (eqs. 10-13, 15-16): the filter's coefficients and gain, the
// inner loop's stability in both forms where our own analysis (not the paper's) puts its
// limits, and the estimate of a known force at the hand of the emulated 2-link arm.
#include <gtest/gtest.h>

#include <complex>

#include "controller_on_core.h"
#include "hil/ctl/control/acceleration_observer.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/util/biquad.h"

namespace hil {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

TEST(AbdobFilter, Eq16AtFullPrecisionIsTheTwoHertzButterworthWithUnitGain) {
  const BiquadCoefficients c = butterworthLowPass(2.0, 0.01);
  // scipy.signal.butter(2, 2 / 50): b = 0.00362168 (1, 2, 1), a = (1, -1.82269493, 0.83718165).
  EXPECT_NEAR(c.b0, 0.0036216815, 1e-10);
  EXPECT_DOUBLE_EQ(c.b1, 2.0 * c.b0);
  EXPECT_DOUBLE_EQ(c.b2, c.b0);
  EXPECT_NEAR(c.a1, -1.8226949252, 1e-10);
  EXPECT_NEAR(c.a2, 0.8371816513, 1e-10);
  EXPECT_NEAR(c.dcGain(), 1.0, 1e-12);  // 1 + a1 + a2 = 0.0145 cancels digits
  // -3 dB and -90 degrees at the cut-off: |H(e^{j w T})| = 1 / sqrt 2.
  const std::complex<double> z = std::polar(1.0, 2.0 * M_PI * 2.0 * 0.01);
  const std::complex<double> h = (c.b0 * z * z + c.b1 * z + c.b2) / (z * z + c.a1 * z + c.a2);
  EXPECT_NEAR(std::abs(h), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::arg(h), -M_PI / 2.0, 1e-12);
}

TEST(AbdobFilter, StartsAtRestAtItsFirstInputWhateverItsGain) {
  // Eq. 16 as printed (a2 = -0.837 in the paper's sign): DC gain 1.0070, not 1.
  const BiquadCoefficients printed{0.0036, 0.0072, 0.0036, -1.8227, 0.837};
  EXPECT_NEAR(printed.dcGain(), 1.0070, 1e-4);
  JointVector g = JointVector::Constant(1, 9.81);
  Biquad<JointVector> f(printed, g);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(f.step(g)(0), 9.81 * printed.dcGain(), 1e-12);
}

// The inner loop alone on a mass M (a joint with J = unit x, no PD): under zero-order hold
// the acceleration sampled at k is what the torque of k-1 and the disturbance d gave;
// tau_bar(k) = -D_hat(k). Returns |D_hat - d| / d after `periods`.
double innerLoopError(ctl::AccelerationObserver::Form form, double g, int periods) {
  const double mass = 2.0, d = 1.0;
  TranslationJacobian j = TranslationJacobian::Zero(3, 1);
  j(0, 0) = 1.0;
  ctl::AccelerationObserver obs(form, butterworthLowPass(2.0, 0.01), g * mass, 1);
  obs.reset(Eigen::Vector3d::Zero(), j);
  JointVector tau = JointVector::Zero(1);
  for (int k = 0; k < periods; ++k) {
    const Eigen::Vector3d a((tau(0) + d) / mass, 0.0, 0.0);
    tau = -obs.update(a, j, tau);
    if (!std::isfinite(tau(0)) || std::abs(tau(0)) > 1e6) return INFINITY;
  }
  return std::abs(obs.estimate()(0) - d) / d;
}

TEST(AccelerationObserver, TheLiteralFormIsStableOnlyBelowANominalToRealMassRatioOf0163) {
  using Form = ctl::AccelerationObserver::Form;
  // The roots of (z - 1) A(z) + g B(z) (A, B: eq. 16) leave the unit circle at g = 0.1637.
  EXPECT_LT(innerLoopError(Form::kLiteral, 0.15, 20000), 1e-6);
  EXPECT_GT(innerLoopError(Form::kLiteral, 0.18, 20000), 1e3);
  EXPECT_GT(innerLoopError(Form::kLiteral, 1.0, 2000), 1e3);  // the paper's M* = I here
}

TEST(AccelerationObserver, TheQFormIsStableUpToANominalToRealMassRatioOf128) {
  using Form = ctl::AccelerationObserver::Form;
  // z A(z) + (g - 1) B(z): its roots leave the unit circle at g = 12.79.
  EXPECT_LT(innerLoopError(Form::kQ, 1.0, 2000), 1e-9);
  EXPECT_LT(innerLoopError(Form::kQ, 12.0, 20000), 1e-6);
  EXPECT_GT(innerLoopError(Form::kQ, 13.5, 20000), 1e3);
}

// On the emulated arm in its horizontal plane (no gravity torque), without friction or
// as-built deviations so that the force is the only unknown: the ABDOB holds the arm, a
// constant force comes on at the hand, and the estimate moves by J^T F, the torque the
// force puts on the joints.
TEST(AccelerationObserver, FindsAConstantForceAtTheHandOfTheEmulatedArm) {
  emu::EmulatorConfig ecfg =
      emu::loadEmulatorConfig(kSrc + "/configs/emulator/planar_2link_horizontal.yaml");
  ecfg.as_built = emu::AsBuiltSpread{};
  for (auto& j : ecfg.plant.joints) {
    j.coulomb_friction = 0.0;
    j.viscous_friction = 0.0;
  }
  emu::EmulatorCore core(ecfg);
  core.reset({});
  test::ControllerOnCore run(core, kSrc + "/configs/controller/planar_2link_abdob_horizontal.yaml",
                             900);
  auto estimate = [&](int cycles) {  // the mean of D_hat over that many cycles
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = 0; k < cycles; ++k) {
      run.runCycle();
      const ctl::LawSignals& s = *run.law().signals();
      sum += Eigen::Vector2d(s.values[3], s.values[4]);  // x, y, z, d_hat1, d_hat2, ...
    }
    return Eigen::Vector2d(sum / cycles);
  };
  ASSERT_EQ(run.law().signals()->names[3], "d_hat1");
  (void)estimate(200);
  const Eigen::Vector2d before = estimate(100);
  emu::WrenchProfile w;
  w.shape = emu::WrenchProfile::Shape::kConstant;
  w.force_n = {15.0, 0.0, -10.0};  // in the arm's plane (base x-z)
  WireError error;
  ASSERT_TRUE(core.setWrench(w, error)) << error.message;
  (void)estimate(400);
  const Eigen::Vector2d after = estimate(100);
  FlangeJacobian jac;
  run.model().flangePose(run.robot().read().q, jac);
  const Eigen::Vector2d expected = jac.topRows<3>().transpose() * Eigen::Vector3d(15.0, 0.0, -10.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(after(i) - before(i), expected(i), 0.02 * std::abs(expected(i)) + 0.02)
        << "joint " << i + 1;
  }
  EXPECT_GT(expected.cwiseAbs().minCoeff(), 1.0);  // a real torque on both joints
}

}  // namespace
}  // namespace hil
