// External force at the flange: the profile shapes, and what the plant does with it.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/disturbances/wrench_profile.h"
#include "hil/emu/sensors/displacement_probe.h"
#include "hil/emu/server/emulator_core.h"

namespace hil::emu {
namespace {

TEST(WrenchProfile, ConstantSinusoidAndSquareFromTheirStartForTheirDuration) {
  WrenchProfile w;
  w.force_n = {0.0, 0.0, -20.0};
  w.frequency_hz = 2.0;
  w.start_ns = 1'000'000'000;
  w.duration_ns = 1'000'000'000;
  w.shape = WrenchProfile::Shape::kConstant;
  EXPECT_EQ(w.at(999'999'999)[2], 0.0);
  EXPECT_EQ(w.at(1'000'000'000)[2], -20.0);
  EXPECT_EQ(w.at(2'000'000'000)[2], 0.0);  // the duration has passed
  w.shape = WrenchProfile::Shape::kSinusoid;
  EXPECT_NEAR(w.at(1'125'000'000)[2], -20.0, 1e-9);  // a quarter period of 2 Hz
  EXPECT_NEAR(w.at(1'250'000'000)[2], 0.0, 1e-9);
  w.shape = WrenchProfile::Shape::kSquare;
  EXPECT_EQ(w.at(1'100'000'000)[2], -20.0);
  EXPECT_EQ(w.at(1'300'000'000)[2], 20.0);
}

TEST(WrenchProfile, StepsClimbOneStepPerStepDurationAndHoldTheLast) {
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kSteps;
  w.force_n = {0.0, 0.0, -9.80665};
  w.start_ns = 1'000'000'000;
  w.steps = 5;
  w.step_ns = 1'500'000'000;
  EXPECT_EQ(w.at(999'999'999)[2], 0.0);
  EXPECT_DOUBLE_EQ(w.at(1'000'000'000)[2], -9.80665);
  EXPECT_DOUBLE_EQ(w.at(2'499'999'999)[2], -9.80665);
  EXPECT_DOUBLE_EQ(w.at(2'500'000'000)[2], -2 * 9.80665);
  EXPECT_DOUBLE_EQ(w.at(7'000'000'000)[2], -5 * 9.80665);
  EXPECT_DOUBLE_EQ(w.at(70'000'000'000)[2], -5 * 9.80665);
}

TEST(WrenchProfile, ATableIsInterpolatedLinearlyAndItsLastSampleHeld) {
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kTable;
  w.start_ns = 1'000'000'000;
  w.table = {{0, {0.0, 0.0, 0.0}}, {500'000'000, {0.0, 0.0, -10.0}}, {1'000'000'000, {4.0, 0, 0}}};
  EXPECT_EQ(w.at(999'999'999)[2], 0.0);  // before the start
  EXPECT_DOUBLE_EQ(w.at(1'250'000'000)[2], -5.0);
  EXPECT_DOUBLE_EQ(w.at(1'500'000'000)[2], -10.0);
  EXPECT_DOUBLE_EQ(w.at(1'750'000'000)[0], 2.0);
  EXPECT_DOUBLE_EQ(w.at(1'750'000'000)[2], -5.0);
  EXPECT_DOUBLE_EQ(w.at(9'000'000'000)[0], 4.0);  // held
}

TEST(DisplacementProbe, ReadsTheGapChangeAlongItsAxisQuantizedAndWithinItsRange) {
  DisplacementProbe p;
  ProbeSetting s;
  s.enabled = true;
  s.axis = Eigen::Vector3d(0, 0, -1);
  s.range_m = 1e-3;
  s.noise_m = 0.0;
  p.mount(s, Eigen::Vector3d(0.3, 0.0, 0.25));
  p.update(Eigen::Vector3d(0.3, 0.001, 0.25 - 4e-4));  // 0.4 mm down, sideways ignored
  ASSERT_TRUE(p.reading(0).valid);
  EXPECT_NEAR(p.reading(0).values[0], 4e-4, 2e-3 / 65536.0);
  p.update(Eigen::Vector3d(0.3, 0.0, 0.25 - 1.5e-3));  // beyond the range
  EXPECT_FALSE(p.reading(0).valid);
  EXPECT_DOUBLE_EQ(p.reading(0).values[0], 1e-3);
  p.unmount();
  EXPECT_FALSE(p.reading(0).valid);
}

TEST(WrenchProfile, AForceOnTheBrakedArmDeflectsItAndAResetRemovesIt) {
  EmulatorCore core(
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml"));
  const double z0 = core.flange().position.z();
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kConstant;
  w.force_n = {0.0, 0.0, -20.0};
  WireError error;
  ASSERT_TRUE(core.setWrench(w, error)) << error.message;
  ASSERT_EQ(core.wrench().start_ns, 0);
  DriveCommandFrame off;  // drives disabled: the brakes hold the motors, the springs give
  off.joint_count = 5;
  for (uint64_t k = 1; k <= 2000; ++k) {
    off.sequence = k;
    core.accept(off);
    core.advance();
  }
  const double sag = z0 - core.flange().position.z();
  // 20 N through joint stiffness of a few thousand N m/rad at ~0.4 m: a few tenths of a mm.
  EXPECT_GT(sag, 1e-4);
  EXPECT_LT(sag, 2e-3);
  core.reset({});
  EXPECT_EQ(core.wrench().shape, WrenchProfile::Shape::kNone);
}

TEST(WrenchProfile, TheCoreRefusesALinkTheRobotDoesNotHaveAndMovesAPastStartToNow) {
  EmulatorCore core(
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml"));
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kConstant;
  w.link = core.dof();  // 0-based: one past the last link
  WireError error;
  EXPECT_FALSE(core.setWrench(w, error));
  EXPECT_EQ(error.code, ErrorCode::kOutOfRange);
  EXPECT_NE(error.message.find("link 6"), std::string::npos) << "what was asked: " << error.message;
  EXPECT_EQ(core.wrench().shape, WrenchProfile::Shape::kNone) << "nothing was set";
  DriveCommandFrame off;
  off.joint_count = 5;
  for (uint64_t k = 1; k <= 10; ++k) {
    off.sequence = k;
    core.accept(off);
    core.advance();
  }
  w.link = core.dof() - 1;
  w.start_ns = 0;  // in the past by now
  EXPECT_TRUE(core.setWrench(w, error));
  EXPECT_EQ(core.wrench().start_ns, core.state().time_ns);
  EXPECT_GT(core.wrench().start_ns, 0);
}

}  // namespace
}  // namespace hil::emu

namespace hil::emu {
namespace {

// A refused request names what was asked, the limit and its unit.
TEST(EmulatorCoreErrors, ARefusedResetOrPayloadNamesTheValueAskedAndTheLimitWithItsUnit) {
  EmulatorCore core(
      loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml"));
  std::vector<double> q(static_cast<size_t>(core.dof()), 0.0);
  q[1] = 7.5;
  WireError error;
  EXPECT_FALSE(core.validateJointPositions(q, error));
  EXPECT_EQ(error.code, ErrorCode::kOutOfRange);
  EXPECT_NE(error.message.find("joint 2"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("7.5"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("] rad"), std::string::npos) << error.message;
  EXPECT_FALSE(core.setPayload(60.0, error));
  EXPECT_NE(error.message.find("payload 60"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("50.000000] kg"), std::string::npos) << error.message;
}

}  // namespace
}  // namespace hil::emu
