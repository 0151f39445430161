// The drive SDK's Robot over a fake drive interface: torques become the drives' own unit
// within their limit, the state is what the feedback says in SI units, the loop ends as
// asked, and every way out (an exception in the callback, a bad torque, a latched fault,
// a stop signal) disables the drives and ends the lease before the caller hears of it;
// refusals are the typed errors a caller can tell apart. Also hil_arm::Model against the
// model it wraps.
#include "hil_arm/robot.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <csignal>
#include <stdexcept>

#include "fake_drive_link.h"
#include "hil/sdk/drive_scaling.h"
#include "hil/sdk/handshake_reply.h"
#include "hil_arm/model.h"
#include "hil_arm/stop_signals.h"
#include "one_joint.h"

namespace hil::test {
namespace {

using hil_arm::Torques;

TEST(Robot, TorquesBecomeVoltsWithinTheLimitAndTheStateCarriesWhatTheDrivesTook) {
  FakeRobot r;
  EXPECT_EQ(r.link->client_name, "fake");
  EXPECT_EQ(r.robot->read().cycle, 0u);
  r.link->push(4096, 1'000'000);  // one motor turn: 2 pi / 10 rad at the joint
  const hil_arm::RobotState& s = r.robot->step(Torques{4.0});
  EXPECT_DOUBLE_EQ(r.link->sent[0].voltage[0], 2.0);  // 4 N m of 20 at 10 V
  EXPECT_TRUE(r.link->sent[0].enable);
  EXPECT_EQ(s.cycle, 1u);
  EXPECT_EQ(s.time_ns, 1'000'000);
  EXPECT_NEAR(s.q(0), 2.0 * M_PI / 10.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.tau_applied(0), 4.0);
  EXPECT_FALSE(s.saturated);
  r.link->push(4096, 2'000'000);
  (void)r.robot->step(Torques{40.0});  // beyond 2 N m x 10 at 10 V
  EXPECT_DOUBLE_EQ(r.link->sent[1].voltage[0], 10.0);
  EXPECT_DOUBLE_EQ(r.robot->read().tau_applied(0), 20.0);
  EXPECT_TRUE(r.robot->read().saturated);
  EXPECT_EQ(r.robot->lastCommand().sequence, 2u);
  EXPECT_DOUBLE_EQ(r.robot->lastCommand().setpoint[0], 10.0);
}

// A digital drive takes per mille of its rated torque (20 N m at the joint here), rounded
// and limited at its maximum; the state says what it took.
TEST(Robot, ADigitalDriveGetsRoundedPerMilleWithinItsLimit) {
  HandshakeInfo hs = ctl::oneJoint();
  hs.command_interface = CommandInterface::kDigitalTorque;
  hs.joints[0].max_torque_permille = 1500;
  const sdk::DriveScaling scaling(hs);
  DriveCommandFrame cmd;
  JointVector applied(1);
  EXPECT_FALSE(scaling.toCommand(JointVector::Constant(1, 4.0123), cmd, applied));
  EXPECT_EQ(cmd.interface, CommandInterface::kDigitalTorque);
  EXPECT_EQ(cmd.torque_permille[0], 201);  // 4.0123 / 20 = 200.6 per mille
  EXPECT_DOUBLE_EQ(applied(0), 0.201 * 20.0);
  EXPECT_TRUE(scaling.toCommand(JointVector::Constant(1, -45.0), cmd, applied));
  EXPECT_EQ(cmd.torque_permille[0], -1500);
  EXPECT_DOUBLE_EQ(applied(0), -30.0);
  EXPECT_DOUBLE_EQ(hs.maxTorqueNm(0), 30.0);
}

TEST(Robot, TheLoopRunsUntilFinishedThenTheDrivesGoOffAndTheLeaseStays) {
  FakeRobot r;
  for (int k = 1; k <= 6; ++k) r.link->push(k, k * 1'000'000);
  std::vector<uint64_t> cycles;
  const uint64_t n = r.robot->control([&](const hil_arm::RobotState& s, double period_s) {
    EXPECT_DOUBLE_EQ(period_s, 1e-3);
    cycles.push_back(s.cycle);
    Torques t{1.0};
    return s.cycle == 3 ? t.finish() : t;
  });
  EXPECT_EQ(n, 4u);
  EXPECT_EQ(cycles, (std::vector<uint64_t>{0, 1, 2, 3}));
  ASSERT_EQ(r.link->sent.size(), 5u);  // four commands, then the drives off
  EXPECT_TRUE(r.link->sent[3].enable);
  EXPECT_FALSE(r.link->sent[4].enable);
  EXPECT_EQ(r.link->goodbyes, 0) << "control() leaves the lease for the next loop";
  r.robot->stop();
  EXPECT_EQ(r.link->goodbyes, 1) << "stop() (as the destructor) ends it";
}

TEST(Robot, AnExceptionInTheCallbackTurnsTheDrivesOffAndEndsTheLeaseFirst) {
  FakeRobot r;
  for (int k = 1; k <= 3; ++k) r.link->push(0, k * 1'000'000);
  bool drives_off_before = false;
  try {
    (void)r.robot->control([&](const hil_arm::RobotState& s, double) -> Torques {
      if (s.cycle == 2) throw std::logic_error("the user's bug");
      return Torques{1.0};
    });
    FAIL() << "the exception was swallowed";
  } catch (const std::logic_error& e) {
    drives_off_before = !r.link->sent.back().enable && r.link->goodbyes == 1;
    EXPECT_STREQ(e.what(), "the user's bug");
  }
  EXPECT_TRUE(drives_off_before);
  EXPECT_THROW(r.robot->step(Torques{1.0}), hil_arm::Exception) << "the robot has stopped";
}

TEST(Robot, ABadTorqueIsNeverSentAndStopsTheRobot) {
  {
    FakeRobot r;
    EXPECT_THROW(r.robot->send(Torques{1.0, 2.0}), hil_arm::Exception);  // two for one joint
    EXPECT_EQ(r.link->goodbyes, 1);
  }
  FakeRobot r;
  EXPECT_THROW(r.robot->send(Torques{std::nan("")}), hil_arm::Exception);
  ASSERT_EQ(r.link->sent.size(), 1u);
  EXPECT_FALSE(r.link->sent[0].enable) << "only the drives-off command went";
}

TEST(Robot, ALatchedFaultIsADriveFaultWithItsWordAndAResetClearsIt) {
  FakeRobot r(ctl::oneJoint(), fault_bit::kEstop);
  try {
    (void)r.robot->control([](const hil_arm::RobotState&, double) { return Torques{0.0}; });
    FAIL() << "the loop ran with a latched e-stop";
  } catch (const hil_arm::DriveFault& e) {
    EXPECT_EQ(e.faultWord(), fault_bit::kEstop);
    EXPECT_NE(std::string(e.what()).find("hilctl faults --clear"), std::string::npos) << e.what();
  }
  FakeRobot again(ctl::oneJoint(), fault_bit::kWatchdog);
  again.link->push(0, 1'000'000, 0);
  again.robot->resetFaults();
  EXPECT_EQ(again.robot->read().fault_word, 0u);
  EXPECT_TRUE(again.link->sent[0].fault_reset);
}

TEST(Robot, ASigintEndsTheLoopWithTheDrivesOffAsInterrupted) {
  FakeRobot r;
  for (int k = 1; k <= 5; ++k) r.link->push(0, k * 1'000'000);
  try {
    (void)r.robot->control([](const hil_arm::RobotState& s, double) {
      if (s.cycle == 1) std::raise(SIGINT);  // the loop's own handler takes it
      return Torques{1.0};
    });
    FAIL() << "SIGINT did not stop the loop";
  } catch (const hil_arm::Interrupted& e) {
    EXPECT_EQ(e.signal(), SIGINT);
  }
  EXPECT_EQ(r.link->goodbyes, 1);
  EXPECT_FALSE(r.link->sent.back().enable);
  EXPECT_EQ(r.link->sent.size(), 3u);  // two commands, then the drives off
}

TEST(Robot, SensorsAreFoundByName) {
  HandshakeInfo hs = ctl::oneJoint();
  hs.sensors.push_back({"accelerometer", "tip", "link1", "sensor", 100.0, 0.0, {"x"}, {"m/s^2"}});
  FakeRobot r(hs);
  EXPECT_FALSE(r.robot->read().sensor("tip").valid);
  EXPECT_THROW(r.robot->read().sensor("t1"), std::out_of_range);
}

TEST(Robot, RefusalsAreTypedErrorsWithTheirData) {
  try {
    sdk::throwRefusal({ErrorCode::kLeaseHeld,
                       "the drive channel is leased to controller 'other@host:1'; it frees ..."},
                      "refused");
  } catch (const hil_arm::LeaseHeld& e) {
    EXPECT_EQ(e.holder(), "other@host:1");
  }
  EXPECT_THROW(sdk::throwRefusal({ErrorCode::kProtocolMismatch, "2"}, "x"),
               hil_arm::IncompatibleVersion);
  EXPECT_THROW(sdk::throwRefusal({ErrorCode::kWrongChannel, "session"}, "x"),
               hil_arm::WrongChannel);
  try {
    sdk::throwRefusal({ErrorCode::kOutOfRange, "12 V"}, "x");
  } catch (const hil_arm::CommandRefused& e) {
    EXPECT_EQ(e.code(), static_cast<int>(ErrorCode::kOutOfRange));
    EXPECT_EQ(e.codeName(), "out-of-range");
  }
}

// M(q) is symmetric and positive definite, and M qdd + bias is the inverse dynamics; the
// Jacobian's linear rows are the flange's finite-difference velocity.
TEST(Robot, AnEndpointWithoutATransportIsANetworkErrorThatSaysWhichFormsWork) {
  try {
    hil_arm::Robot robot("/tmp/hil-drive");
    FAIL() << "a path without ipc:// was accepted";
  } catch (const hil_arm::NetworkException& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'/tmp/hil-drive' has no transport"), std::string::npos) << what;
    EXPECT_NE(what.find("ipc://PATH"), std::string::npos) << what;
    EXPECT_NE(what.find("shm://NAME"), std::string::npos) << what;
  }
}

TEST(Model, MassMatrixBiasGravityAndJacobianAgreeWithTheDynamics) {
  const hil_arm::Model m(std::string(HIL_SOURCE_DIR) + "/configs/robots/dobdpf_5dof.urdf");
  ASSERT_EQ(m.dof(), 5);
  EXPECT_EQ(m.jointNames().size(), 5u);
  hil_arm::JointVector q(5), qd(5), qdd(5);
  q << 0.1, 0.4, -0.3, 0.2, 0.5;
  qd << 0.3, -0.2, 0.1, 0.4, -0.5;
  qdd << 1.0, -2.0, 0.5, 0.3, 0.1;
  const hil_arm::MassMatrix M = m.massMatrix(q);
  EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
  const hil_arm::JointVector tau = M * qdd + m.biasForces(q, qd);
  EXPECT_LT((tau - m.inverseDynamics(q, qd, qdd)).norm(), 1e-9);
  EXPECT_LT((m.gravity(q) - m.biasForces(q, hil_arm::JointVector::Zero(5))).norm(), 1e-12);
  const double h = 1e-7;
  const Eigen::Vector3d v =
      (m.flangePose(q + h * qd).translation() - m.flangePose(q - h * qd).translation()) / (2 * h);
  EXPECT_LT((m.jacobian(q).topRows<3>() * qd - v).norm(), 1e-6);
}

}  // namespace
}  // namespace hil::test
