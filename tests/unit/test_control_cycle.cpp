// hil-controller's cycle against a fake drive interface (a scripted DriveLink): what it
// sends, what the law sees, and how it stops (encoder jump, fault word, lost feedback),
// before the program (latched faults, a law that never gets ready) and during it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hil/ctl/run/control_cycle.h"

namespace hil::ctl {
namespace {

// One joint, gear 10, 2 N m rated at 10 V, 4096 counts per motor turn.
HandshakeInfo oneJoint() {
  HandshakeInfo h;
  h.robot_name = "fake";
  h.joints.push_back({"j1", 4096, 10.0, 2.0, 10.0});
  h.control_period_ns = 1'000'000;
  return h;
}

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

// Writes `rows` cycles to a log at `path` with `limits`; returns nothing, the files speak.
void writeLog(const HandshakeInfo& hs, const std::string& path, const LogLimits& limits, int rows) {
  CycleLog log(hs, 0, nullptr, path, limits);
  DriveFeedbackFrame fb;
  fb.joint_count = 1;
  DriveCommandFrame cmd;
  cmd.joint_count = 1;
  ReferenceSample ref;
  ref.q = ref.qd = ref.qdd = JointVector::Zero(1);
  ref.cartesian.setZero();
  const JointVector q = JointVector::Constant(1, 0.25), tau = JointVector::Constant(1, -1.5);
  for (int k = 1; k <= rows; ++k) {
    fb.emulator_time_ns = k * 1'000'000;
    cmd.sequence = static_cast<uint64_t>(k);
    log.add(fb, ref, q, cmd, tau);
  }
  log.finish();
}

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// --max-size, --rotate: parts of at most the size, each opening with the header, that
// together are the log written whole; with rotate, only the newest parts are left.
TEST(CycleLogParts, EachPartHasTheHeaderAndTogetherTheyAreTheWholeLog) {
  const HandshakeInfo hs = oneJoint();
  const std::string dir = testing::TempDir() + "/cycle-log-parts-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  writeLog(hs, dir + "/whole.csv", {}, 500);
  const std::vector<std::string> whole = linesOf(dir + "/whole.csv");
  ASSERT_EQ(whole.size(), 501u);
  const uint64_t max = 2048;
  writeLog(hs, dir + "/parts.csv", {max, 0}, 500);
  std::vector<std::string> joined{whole[0]};
  size_t parts = 0;
  for (;; ++parts) {
    const std::string p = dir + "/parts.csv" + (parts ? "." + std::to_string(parts) : "");
    if (!std::filesystem::exists(p)) break;
    EXPECT_LE(std::filesystem::file_size(p), max) << p;
    const std::vector<std::string> lines = linesOf(p);
    ASSERT_GE(lines.size(), 2u) << p;
    EXPECT_EQ(lines[0], whole[0]) << p << ": its own header";
    joined.insert(joined.end(), lines.begin() + 1, lines.end());
  }
  EXPECT_GE(parts, 8u);
  EXPECT_EQ(joined, whole);
  writeLog(hs, dir + "/rotated.csv", {max, 3}, 500);
  EXPECT_FALSE(std::filesystem::exists(dir + "/rotated.csv"));
  size_t kept = 0;
  for (size_t i = 1; i < parts; ++i) {
    const bool here = std::filesystem::exists(dir + "/rotated.csv." + std::to_string(i));
    EXPECT_EQ(here, i + 3 >= parts) << i;
    kept += here ? 1 : 0;
  }
  EXPECT_EQ(kept, 3u);
  EXPECT_EQ(linesOf(dir + "/rotated.csv." + std::to_string(parts - 1)).back(), whole.back());
  EXPECT_THROW(writeLog(hs, dir + "/tiny.csv", {64, 0}, 1), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hil::ctl
