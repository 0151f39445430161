// hil-controller's cycle on the SDK's Robot over a fake drive interface (a scripted
// DriveLink): what it sends, what the law sees, and how it stops (encoder jump, fault
// word, lost feedback), before the program (latched faults, a law that never gets ready)
// and during it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fake_drive_link.h"
#include "hil/ctl/run/control_cycle.h"
#include "one_joint.h"
#include "scratch.h"

namespace hil::ctl {
namespace {

// A law that returns scripted torques and keeps what it was given.
class RecordingLaw : public ControlLaw {
 public:
  bool ready(const Measurement&) override { return ++readies > wait; }
  void reset(const Measurement&) override {}
  const JointVector& update(const CycleInput& in) override {
    applied.push_back(in.torque_applied(0));
    measured.push_back(in.measured.q_motor(0));
    out = JointVector::Constant(1, torques.empty() ? 0.0 : torques[applied.size() - 1]);
    return out;
  }
  int wait = 0, readies = 0;
  std::vector<double> torques, applied, measured;
  JointVector out;
};

struct Rig : test::FakeRobot {
  RecordingLaw law;
  Supervisor supervisor{10.0, 0.5, 1e-3};
  CycleLog log{robot->info(), 100};
  CycleState s;
  ReferenceSample ref;
  CycleParts parts{*robot, law, supervisor, log};
  explicit Rig(const HandshakeInfo& hs = oneJoint()) : FakeRobot(hs) {
    ref.q = ref.qd = ref.qdd = JointVector::Zero(1);
    ref.cartesian.setZero();
    supervisor.start(measurementOf(robot->read()));
  }
};

TEST(ControlCycle, EachCycleSendsTheNextSequenceAndTheLawSeesWhatTheDrivesTook) {
  Rig r;
  r.law.torques = {4.0, 40.0, -8.0};  // the middle one is beyond 2 N m x 10 at 10 V
  for (int k = 0; k < 3; ++k) r.link->push(k, (k + 1) * 1'000'000);
  for (size_t k = 0; k < 3; ++k) runCycle(r.parts, r.ref, k, r.s);
  ASSERT_EQ(r.link->sent.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.link->sent[k].sequence, k + 1);
    EXPECT_EQ(r.link->sent[k].controller_time_ns, static_cast<int64_t>(k) * 1'000'000);
    EXPECT_TRUE(r.link->sent[k].enable);
  }
  EXPECT_DOUBLE_EQ(r.link->sent[0].voltage[0], 2.0);   // 4 N m of 20 at 10 V
  EXPECT_DOUBLE_EQ(r.link->sent[1].voltage[0], 10.0);  // clipped
  EXPECT_DOUBLE_EQ(r.link->sent[2].voltage[0], -4.0);
  EXPECT_EQ(r.s.saturated, 1u);
  // The law is given the torque the drives took for the command before (T_com of eq. 1).
  EXPECT_EQ(r.law.applied, (std::vector<double>{0.0, 4.0, 20.0}));
  // Encoder counts become joint angles through CPR and gear: 1 count = 2 pi / 40960 rad.
  EXPECT_NEAR(r.law.measured[2], 1 * 2 * M_PI / 40960.0, 1e-15);
  ASSERT_EQ(r.log.size(), 3u);
  EXPECT_DOUBLE_EQ(r.log[1].torque[0], 20.0);
  EXPECT_EQ(r.log[2].sequence, 3u);
}

// The controller's own limits stop it with the joint (SupervisorLimit); the drive
// interface's stops are the SDK's typed errors (test_robot.cpp), which reach the cycle's
// caller with the drives already off.
TEST(ControlCycle, AnEncoderJumpAFaultWordAndLostFeedbackStopItWithTheReason) {
  {
    Rig r;
    r.link->push(20000, 1'000'000);  // 3 rad in 1 ms: beyond 10 rad/s
    (void)r.robot->stepDisabled();
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "an encoder jump went by";
    } catch (const SupervisorLimit& e) {
      EXPECT_NE(std::string(e.what()).find("joint 1 encoder moved"), std::string::npos);
      EXPECT_EQ(e.joint(), 1);
    }
    EXPECT_EQ(r.link->sent.size(), 1u) << "nothing sent on a bad reading";
  }
  {
    Rig r;
    r.link->push(0, 1'000'000, fault_bit::kDriveFault);
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "a fault word went by";
    } catch (const hil_arm::DriveFault& e) {
      EXPECT_NE(std::string(e.what()).find("fault word 2 (drive fault)"), std::string::npos);
      EXPECT_EQ(e.faultWord(), fault_bit::kDriveFault);
    }
    EXPECT_EQ(r.link->goodbyes, 1) << "the lease ended before the caller heard of it";
    EXPECT_FALSE(r.link->sent.back().enable) << "and the drives went off first";
  }
  {
    Rig r;  // nothing scripted: the feedback never comes
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "lost feedback went by";
    } catch (const hil_arm::FeedbackLost& e) {
      EXPECT_NE(std::string(e.what()).find("feedback lost"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("after command 1"), std::string::npos);
    }
  }
  {
    Rig r;
    r.link->script.push_back({{}, {ErrorCode::kNotConnected, "restarted"}});
    EXPECT_THROW(runCycle(r.parts, r.ref, 0, r.s), hil_arm::ConnectionClosed);
  }
}

TEST(ControlCycle, LatchedFaultsAreResetOnlyWhenAskedAndALawThatNeverGetsReadyGivesUp) {
  {
    test::FakeRobot latched(oneJoint(), fault_bit::kWatchdog);
    EXPECT_THROW(clearLatchedFaults(*latched.robot, false), hil_arm::DriveFault);
    EXPECT_TRUE(latched.link->sent.empty()) << "without --fault-reset nothing is sent";
    latched.link->push(0, 1'000'000, fault_bit::kWatchdog);  // its cause not yet gone
    latched.link->push(0, 2'000'000, 0);
    clearLatchedFaults(*latched.robot, true);
    ASSERT_EQ(latched.link->sent.size(), 2u);
    EXPECT_TRUE(latched.link->sent[0].fault_reset);
    EXPECT_FALSE(latched.link->sent[0].enable) << "the reset does not enable";
    EXPECT_EQ(latched.robot->read().fault_word, 0u);
  }
  Rig r;
  r.law.wait = 3;
  for (int k = 0; k < 3; ++k) r.link->push(0, (3 + k) * 1'000'000);
  waitUntilReady(*r.robot, r.law);
  EXPECT_EQ(r.law.readies, 4);
  EXPECT_FALSE(r.link->sent.back().enable) << "drives disabled while waiting";
  r.law.wait = 1000;
  r.law.readies = 0;
  for (int k = 0; k < 300; ++k) r.link->push(0, (10 + k) * 1'000'000);
  EXPECT_THROW(waitUntilReady(*r.robot, r.law), LawNotReady);
  EXPECT_EQ(r.law.readies, 201);
}

// The drives-off commands (while a law gets ready, at a stop, with a fault reset) are in
// the drives' own interface: a digital drive refuses volts, even zero ones.
TEST(ControlCycle, DrivesOffCommandsSpeakTheDrivesInterface) {
  HandshakeInfo digital = oneJoint();
  digital.command_interface = CommandInterface::kDigitalTorque;
  digital.joints[0].max_torque_permille = 1000;
  test::FakeRobot r(digital, fault_bit::kWatchdog);
  r.link->push(0, 1'000'000, fault_bit::kWatchdog);
  (void)r.robot->stepDisabled();
  r.link->push(0, 2'000'000);
  clearLatchedFaults(*r.robot, true);
  r.robot->stop();
  ASSERT_EQ(r.link->sent.size(), 3u);
  for (const DriveCommandFrame& c : r.link->sent) {
    EXPECT_EQ(c.interface, CommandInterface::kDigitalTorque);
    EXPECT_FALSE(c.enable);
  }
  EXPECT_TRUE(r.link->sent[1].fault_reset);
}

// A disk that refuses every write after the log's header (ENOSPC).
ssize_t fullDisk(int, const void*, size_t) {
  errno = ENOSPC;
  return -1;
}

// The row that could not be written is the cycle's last (its command was sent: the caller
// disables the drives at once), and the stop names the file and the error.
TEST(ControlCycle, ALogThatCannotBeWrittenStopsTheCycleAtItsRow) {
  Rig r;
  const std::string path = hil::test::scratchPath("full-disk.csv");
  CycleLog log(r.robot->info(), 0, nullptr, path);
  log.setWriteFn(fullDisk);
  const CycleParts parts{*r.robot, r.law, r.supervisor, log};
  size_t k = 0;
  try {
    for (; k < 5000; ++k) {
      r.link->push(0, static_cast<int64_t>(k + 1) * 1'000'000);
      runCycle(parts, r.ref, k, r.s);
    }
    FAIL() << "5000 cycles ran on a disk that takes nothing";
  } catch (const LogWriteFailed& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write log " + path + ": No space left on device"),
              std::string::npos)
        << e.what();
  }
  // The log is flushed once per emulated second: the flush with the row of 1 s failed.
  EXPECT_EQ(k, 1000u);
  EXPECT_EQ(r.link->sent.size(), k + 1);
  std::filesystem::remove(path);
}

// The stop of one cycle on `r`: the reason the cycle's caller branches on.
hil_arm::StopReason stopOf(Rig& r, const CycleParts& parts) {
  try {
    for (size_t k = 0; k < 5000; ++k) runCycle(parts, r.ref, k, r.s);
  } catch (const hil_arm::Exception& e) {
    return e.reason();
  }
  ADD_FAILURE() << "no stop";
  return {};
}
hil_arm::StopReason stopOf(Rig& r) {
  return stopOf(r, r.parts);
}

// Every stop reaches the caller as a hil_arm::Exception whose reason() has the kind and
// that kind's data: one place (controller_run.cpp) decides on them, not the messages.
TEST(ControlCycle, EachStopIsReportedByItsKindWithItsData) {
  HandshakeInfo two = oneJoint();
  two.joints.push_back(two.joints[0]);
  {
    Rig r(two);
    r.ref.q = r.ref.qd = r.ref.qdd = JointVector::Zero(2);
    r.ref.q(1) = 0.6;  // joint 2 beyond the 0.5 rad following error
    r.link->push(0, 1'000'000);
    const hil_arm::StopReason stop = stopOf(r);
    EXPECT_EQ(stop.kind, hil_arm::StopKind::kLimit);
    EXPECT_EQ(stop.joint, 2);
  }
  {
    Rig r;
    r.link->push(0, 1'000'000, fault_bit::kDriveFault | fault_bit::kWatchdog);
    const hil_arm::StopReason stop = stopOf(r);
    EXPECT_EQ(stop.kind, hil_arm::StopKind::kDriveFault);
    EXPECT_EQ(stop.fault_word, fault_bit::kDriveFault | fault_bit::kWatchdog);
  }
  {
    Rig r;  // nothing scripted: the feedback never comes
    EXPECT_EQ(stopOf(r).kind, hil_arm::StopKind::kFeedbackLost);
  }
  {
    Rig r;
    r.link->script.push_back({{}, {ErrorCode::kOutOfRange, "12 V"}});
    const hil_arm::StopReason stop = stopOf(r);
    EXPECT_EQ(stop.kind, hil_arm::StopKind::kCommandRefused);
    EXPECT_EQ(stop.code, static_cast<int>(ErrorCode::kOutOfRange));
  }
  {
    Rig r;
    r.link->script.push_back({{}, {ErrorCode::kNotConnected, "restarted"}});
    EXPECT_EQ(stopOf(r).kind, hil_arm::StopKind::kConnectionClosed);
  }
  {
    Rig r;
    const std::string path = hil::test::scratchPath("kinds.csv");
    CycleLog log(r.robot->info(), 0, nullptr, path);
    log.setWriteFn(fullDisk);
    for (int k = 0; k < 1001; ++k) r.link->push(0, static_cast<int64_t>(k + 1) * 1'000'000);
    EXPECT_EQ(stopOf(r, {*r.robot, r.law, r.supervisor, log}).kind, hil_arm::StopKind::kOutputLost);
    std::filesystem::remove(path);
  }
  Rig r;
  r.law.wait = 1000;
  for (int k = 0; k < 300; ++k) r.link->push(0, (10 + k) * 1'000'000);
  try {
    waitUntilReady(*r.robot, r.law);
    FAIL() << "a law that never got ready started";
  } catch (const hil_arm::Exception& e) {
    EXPECT_EQ(e.reason().kind, hil_arm::StopKind::kNotReady);
  }
}

}  // namespace
}  // namespace hil::ctl
