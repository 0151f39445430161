// hil-controller's cycle against a fake drive interface (a scripted DriveLink): what it
// sends, what the law sees, and how it stops (encoder jump, fault word, lost feedback),
// before the program (latched faults, a law that never gets ready) and during it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hil/ctl/run/control_cycle.h"
#include "one_joint.h"

namespace hil::ctl {
namespace {

// A drive interface that answers every command with the next scripted frame (or an
// error, or nothing), and keeps what it was sent.
class FakeDriveLink : public DriveLink {
 public:
  HandshakeInfo connect(const std::string&, std::chrono::milliseconds) override {
    return oneJoint();
  }
  ReceiveStatus receive(DriveFeedbackFrame& fb, WireError& e, std::chrono::milliseconds) override {
    if (script.empty()) return ReceiveStatus::kTimeout;
    const auto next = script.front();
    script.pop_front();
    if (next.second.code != ErrorCode::kUnspecified) {
      e = next.second;
      return ReceiveStatus::kError;
    }
    fb = next.first;
    return ReceiveStatus::kFeedback;
  }
  bool send(const DriveCommandFrame& c) override {
    sent.push_back(c);
    return true;
  }
  void goodbye() override { ++goodbyes; }

  void push(int64_t counts, int64_t time_ns, uint32_t fault_word = 0) {
    DriveFeedbackFrame f;
    f.joint_count = 1;
    f.encoder_counts[0] = counts;
    f.emulator_time_ns = time_ns;
    f.sequence = sent.size() + script.size();
    f.fault_word = fault_word;
    script.push_back({f, {}});
  }
  std::deque<std::pair<DriveFeedbackFrame, WireError>> script;
  std::vector<DriveCommandFrame> sent;
  int goodbyes = 0;
};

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

struct Rig {
  FakeDriveLink link;
  RecordingLaw law;
  HandshakeInfo hs = oneJoint();
  Supervisor supervisor{10.0, 0.5, 1e-3};
  DriveScaling scaling{hs};
  CycleLog log{hs, 100};
  CycleState s;
  ReferenceSample ref;
  CycleParts parts{link, law, supervisor, scaling, log, hs, std::chrono::milliseconds(10)};
  Rig() {
    ref.q = ref.qd = ref.qdd = JointVector::Zero(1);
    ref.cartesian.setZero();
    s.torque_applied = JointVector::Zero(1);
    s.command.joint_count = 1;
    s.command.enable = true;
    s.feedback.joint_count = 1;  // the frame waitUntilReady leaves
    const JointVector q0 = JointVector::Zero(1);
    supervisor.start({0, q0, s.feedback});
  }
};

TEST(ControlCycle, EachCycleSendsTheNextSequenceAndTheLawSeesWhatTheDrivesTook) {
  Rig r;
  r.law.torques = {4.0, 40.0, -8.0};  // the middle one is beyond 2 N m x 10 at 10 V
  for (int k = 0; k < 3; ++k) r.link.push(k, (k + 1) * 1'000'000);
  for (size_t k = 0; k < 3; ++k) runCycle(r.parts, r.ref, k, r.s);
  ASSERT_EQ(r.link.sent.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.link.sent[k].sequence, k + 1);
    EXPECT_EQ(r.link.sent[k].controller_time_ns, static_cast<int64_t>(k) * 1'000'000);
    EXPECT_TRUE(r.link.sent[k].enable);
  }
  EXPECT_DOUBLE_EQ(r.link.sent[0].voltage[0], 2.0);   // 4 N m of 20 at 10 V
  EXPECT_DOUBLE_EQ(r.link.sent[1].voltage[0], 10.0);  // clipped
  EXPECT_DOUBLE_EQ(r.link.sent[2].voltage[0], -4.0);
  EXPECT_EQ(r.s.saturated, 1u);
  // The law is given the torque the drives took for the command before (T_com of eq. 1).
  EXPECT_EQ(r.law.applied, (std::vector<double>{0.0, 4.0, 20.0}));
  // Encoder counts become joint angles through CPR and gear: 1 count = 2 pi / 40960 rad.
  EXPECT_NEAR(r.law.measured[2], 1 * 2 * M_PI / 40960.0, 1e-15);
  ASSERT_EQ(r.log.size(), 3u);
  EXPECT_DOUBLE_EQ(r.log[1].torque[0], 20.0);
  EXPECT_EQ(r.log[2].sequence, 3u);
}

// A digital drive takes per mille of its rated torque (20 N m at the joint here), rounded
// and limited at its maximum; the law is given what it took.
TEST(ControlCycle, ADigitalDriveGetsRoundedPerMilleWithinItsLimit) {
  HandshakeInfo hs = oneJoint();
  hs.command_interface = CommandInterface::kDigitalTorque;
  hs.joints[0].max_torque_permille = 1500;
  const DriveScaling scaling(hs);
  DriveCommandFrame cmd;
  JointVector applied(1);
  EXPECT_FALSE(scaling.toCommand(JointVector::Constant(1, 4.0123), cmd, applied));
  EXPECT_EQ(cmd.interface, CommandInterface::kDigitalTorque);
  EXPECT_EQ(cmd.torque_permille[0], 201);  // 4.0123 / 20 = 200.6 per mille
  EXPECT_DOUBLE_EQ(applied(0), 0.201 * 20.0);
  EXPECT_TRUE(scaling.toCommand(JointVector::Constant(1, -45.0), cmd, applied));
  EXPECT_EQ(cmd.torque_permille[0], -1500);
  EXPECT_DOUBLE_EQ(applied(0), -30.0);
}

TEST(ControlCycle, AnEncoderJumpAFaultWordAndLostFeedbackStopItWithTheReason) {
  {
    Rig r;
    r.s.feedback.joint_count = 1;
    r.s.feedback.encoder_counts[0] = 20000;  // 3 rad in 1 ms: beyond 10 rad/s
    r.s.feedback.emulator_time_ns = 1'000'000;
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "an encoder jump went by";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("joint 1 encoder moved"), std::string::npos);
    }
    EXPECT_TRUE(r.link.sent.empty()) << "nothing sent on a bad reading";
  }
  {
    Rig r;
    r.link.push(0, 1'000'000, fault_bit::kDriveFault);
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "a fault word went by";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("fault word 2 (drive fault)"), std::string::npos);
    }
  }
  {
    Rig r;  // nothing scripted: the feedback never comes
    try {
      runCycle(r.parts, r.ref, 0, r.s);
      FAIL() << "lost feedback went by";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("feedback lost"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("after command 1"), std::string::npos);
    }
  }
  {
    Rig r;
    r.link.script.push_back({{}, {ErrorCode::kNotConnected, "restarted"}});
    EXPECT_THROW(runCycle(r.parts, r.ref, 0, r.s), std::runtime_error);
  }
}

TEST(ControlCycle, LatchedFaultsAreResetOnlyWhenAskedAndALawThatNeverGetsReadyGivesUp) {
  Rig r;
  HandshakeInfo latched = r.hs;
  latched.fault_word = fault_bit::kWatchdog;
  r.s.feedback.fault_word = fault_bit::kWatchdog;
  EXPECT_THROW(clearLatchedFaults(r.link, latched, false, r.s, std::chrono::milliseconds(10)),
               std::runtime_error);
  EXPECT_TRUE(r.link.sent.empty()) << "without --fault-reset nothing is sent";
  r.link.push(0, 1'000'000, fault_bit::kWatchdog);  // its cause not yet gone
  r.link.push(0, 2'000'000, 0);
  clearLatchedFaults(r.link, latched, true, r.s, std::chrono::milliseconds(10));
  ASSERT_EQ(r.link.sent.size(), 2u);
  EXPECT_TRUE(r.link.sent[0].fault_reset);
  EXPECT_FALSE(r.link.sent[0].enable) << "the reset does not enable";
  EXPECT_EQ(r.s.feedback.fault_word, 0u);

  r.law.wait = 3;
  for (int k = 0; k < 3; ++k) r.link.push(0, (3 + k) * 1'000'000);
  waitUntilReady(r.link, r.law, r.hs, r.s, std::chrono::milliseconds(10));
  EXPECT_EQ(r.law.readies, 4);
  EXPECT_FALSE(r.link.sent.back().enable) << "drives disabled while waiting";
  r.law.wait = 1000;
  r.law.readies = 0;
  for (int k = 0; k < 300; ++k) r.link.push(0, (10 + k) * 1'000'000);
  EXPECT_THROW(waitUntilReady(r.link, r.law, r.hs, r.s, std::chrono::milliseconds(10)),
               std::runtime_error);
  EXPECT_EQ(r.law.readies, 201);
}

// The drives-off commands (while a law gets ready, at a stop, with a fault reset) are in
// the drives' own interface: a digital drive refuses volts, even zero ones.
TEST(ControlCycle, DrivesOffCommandsSpeakTheDrivesInterface) {
  Rig r;
  r.hs.command_interface = CommandInterface::kDigitalTorque;
  sendDisabled(r.link, r.hs, r.s);
  r.hs.fault_word = r.s.feedback.fault_word = fault_bit::kWatchdog;
  r.link.push(0, 1'000'000);
  clearLatchedFaults(r.link, r.hs, true, r.s, std::chrono::milliseconds(10));
  ASSERT_EQ(r.link.sent.size(), 2u);
  for (const DriveCommandFrame& c : r.link.sent) {
    EXPECT_EQ(c.interface, CommandInterface::kDigitalTorque);
    EXPECT_FALSE(c.enable);
  }
  EXPECT_TRUE(r.link.sent[1].fault_reset);
}

// A disk that refuses every write after the log's header (ENOSPC).
ssize_t fullDisk(int, const void*, size_t) {
  errno = ENOSPC;
  return -1;
}

// The row that could not be written is the cycle's last: its command is not sent, and the
// stop names the file and the error (the caller disables the drives).
TEST(ControlCycle, ALogThatCannotBeWrittenStopsTheCycleBeforeItsCommand) {
  Rig r;
  const std::string path = testing::TempDir() + "/full-disk-" + std::to_string(::getpid()) + ".csv";
  CycleLog log(r.hs, 0, nullptr, path);
  log.setWriteFn(fullDisk);
  const CycleParts parts{
      r.link, r.law, r.supervisor, r.scaling, log, r.hs, std::chrono::milliseconds(10)};
  size_t k = 0;
  try {
    for (; k < 5000; ++k) {
      r.link.push(0, static_cast<int64_t>(k + 1) * 1'000'000);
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
  EXPECT_EQ(r.link.sent.size(), k);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace hil::ctl
