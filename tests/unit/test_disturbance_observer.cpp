// The DOB (eq. 1) against a known disturbance on the emulated plant; the Q filter's
// design; the DPF law's limits (eq. 2).
#include <gtest/gtest.h>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/control/disturbance_observer.h"
#include "hil/ctl/control/dob_dpf_law.h"
#include "hil/ctl/control/dual_position_feedback.h"
#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/ctl/control/semi_closed_loop_config.h"
#include "hil/emu/config/as_built.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/server/emulator_core.h"

namespace hil {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

TEST(DualPositionFeedback, LargeTauIsTheSemiClosedLoopSmallTauTheFullyClosedLoop) {
  JointVector gap = JointVector::Constant(2, 1e-3);
  ctl::DualPositionFeedback slow(2, 1e3, 1e-3), fast(2, 1e-4, 1e-3), paper(2, 0.05, 1e-3);
  JointVector s, f, p;
  for (int k = 0; k < 1000; ++k) {
    s = slow.update(gap);
    f = fast.update(gap);
    p = paper.update(gap);
  }
  EXPECT_LT(s(0), 1e-3 * 1e-3 * 1.01);  // after 1 s of a 1000 s lag: 0.1 % of the gap
  EXPECT_NEAR(f(0), 1e-3, 1e-12);       // passes the external position at once
  EXPECT_NEAR(p(0), 1e-3 * (1 - std::exp(-1.0 / 0.05)), 1e-9);
}

// The DOB-DPF unit without friction, as-built deviations or DAC quantization, so that
// the only unknown torque is the payload's.
emu::EmulatorConfig idealDobdpf() {
  emu::EmulatorConfig ecfg = emu::loadEmulatorConfig(kSrc + "/configs/emulator/dobdpf.yaml");
  ecfg.as_built = emu::AsBuiltSpread{};
  for (auto& j : ecfg.plant.joints) {
    j.coulomb_friction = 0.0;
    j.viscous_friction = 0.0;
    j.errors = {};  // the reducers' and motors' imperfections are disturbances too
  }
  for (auto& d : ecfg.drives) d.dac_bits = 0;
  return ecfg;
}

// The joint angles the motor encoders give (2^20 counts, gear 100).
JointVector encoderAngles(const emu::EmulatorCore& core) {
  JointVector q(5);
  for (int i = 0; i < 5; ++i) {
    q(i) = static_cast<double>(core.feedback().encoder_counts[static_cast<size_t>(i)]) / 1048576.0 *
           2 * M_PI / 100.0;
  }
  return q;
}

// `cycles` periods of `law` holding home on `core`, the DOB fed the torque applied.
void holdHome(emu::EmulatorCore& core, const emu::EmulatorConfig& ecfg, ctl::SemiClosedLoop& law,
              ctl::DisturbanceObserver& dob, uint64_t cycles) {
  JointVector q_ref(5), zero = JointVector::Zero(5), torque = zero;
  for (int i = 0; i < 5; ++i) q_ref(i) = ecfg.plant.home[static_cast<size_t>(i)];
  law.reset(encoderAngles(core));
  dob.reset(encoderAngles(core));
  DriveCommandFrame cmd;
  cmd.joint_count = 5;
  cmd.enable = true;
  for (uint64_t k = 1; k <= cycles; ++k) {
    const JointVector q = encoderAngles(core);
    dob.update(torque, q);
    const JointVector& tau = law.update({&q_ref, &zero, &zero}, q);
    for (int i = 0; i < 5; ++i) {
      const double rated = ecfg.drives[static_cast<size_t>(i)].rated_torque;
      cmd.voltage[static_cast<size_t>(i)] =
          std::clamp(tau(i) / (100.0 * rated) * 10.0, -10.0, 10.0);
      torque(i) = cmd.voltage[static_cast<size_t>(i)] / 10.0 * rated * 100.0;
    }
    cmd.sequence = k;
    core.accept(cmd);
    core.advance();
  }
}

// The conventional loop holds the arm at home on the emulated plant (no friction, no
// as-built deviations, so that the only unknown torque is the payload's); the DOB must
// find the 2.2 kg payload's gravity torque, which the emulator's plant computes.
TEST(DisturbanceObserver, ConvergesToAPayloadsTorqueOnTheEmulatedPlant) {
  const emu::EmulatorConfig ecfg = idealDobdpf();
  emu::EmulatorCore core(ecfg);
  WireError payload_error;
  ASSERT_TRUE(core.setPayload(2.2, payload_error)) << payload_error.message;
  core.reset({});
  emu::ArmPlant plant(emu::applyAsBuilt(ecfg).plant);

  const std::string file = kSrc + "/configs/controller/dobdpf_dob_dpf.yaml";
  const YamlReader root = YamlReader::load(file);
  const RigidBodyModel model(ctl::loadControllerConfig(file).robot);
  const ctl::SemiClosedLoopConfig loop = ctl::readSemiClosedLoop(root, 5);
  double cutoff_hz = 0.0, tau_s = 0.0;
  ctl::readDob(root, cutoff_hz, tau_s);
  std::vector<double> rotor;
  for (const auto& g : loop.gains) rotor.push_back(g.rotor_inertia * 1e4);
  ctl::DisturbanceObserver dob(model, rotor, cutoff_hz, 1e-3);
  ctl::SemiClosedLoop law(model, loop.gains, {100, 100, 100, 100, 100}, loop.options, 1e-3);
  holdHome(core, ecfg, law, dob, 3000);
  // The payload's torque at each joint: the plant's gravity torque with minus without, on
  // the unit as built (its geometry moves the payload's lever) where the link sags to.
  emu::PlantState at = core.state();
  const emu::JointArray with = plant.gravityTorque(at);
  at.payload_kg = 0.0;
  const emu::JointArray without = plant.gravityTorque(at);
  for (int i = 0; i < 3; ++i) {
    const double expected = with[static_cast<size_t>(i)] - without[static_cast<size_t>(i)];
    EXPECT_NEAR(dob.estimate()(i), expected, 0.01 * std::abs(expected) + 0.02) << "joint " << i + 1;
  }
  EXPECT_GT(std::abs(with[1] - without[1]), 5.0);  // a real load on the shoulder
}

}  // namespace
}  // namespace hil
