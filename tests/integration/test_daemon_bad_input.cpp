// Bad input on the real daemon's sockets gets a typed error reply, and the daemon keeps
// serving: malformed bytes, unknown messages, commands before the handshake, wrong joint
// count, NaN, out-of-range and stale commands, a second controller, oversized frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include <cmath>
#include <csignal>
#include <fstream>

#include "daemon_fixture.h"
#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"
#include "raw_drive_peer.h"
#include "scratch.h"

namespace hil::test {
namespace {

DriveCommandFrame cmd(uint64_t seq, int joints = 5) {
  DriveCommandFrame c;
  c.sequence = seq;
  c.enable = false;
  c.joint_count = joints;
  return c;
}

class DriveInput : public OverDriveTransports<> {
 protected:
  // Before a Hello, each from a peer of its own: over shm:// a first message that is not an
  // accepted Hello is answered and the connection closed.
  void expectRefusedBeforeHello() {
    {
      RawDrivePeer bad(ctx_, drive_);
      bad.sendRaw(std::string("\xff\xff\xff\xff garbage", 13));
      EXPECT_EQ(bad.expectError(), ErrorCode::kMalformed);
    }
    {
      RawDrivePeer bad(ctx_, drive_);
      bad.sendRaw("");   // parses as an empty ControllerMessage: nothing set
      if (shmDrive()) {  // where it is a connect packet without a Hello, refused by the transport
        EXPECT_NE(bad.refusal().find("a connect packet without a Hello"), std::string::npos);
      } else {
        EXPECT_EQ(bad.expectError(), ErrorCode::kUnknownMessage);
      }
    }
    {
      RawDrivePeer bad(ctx_, drive_);
      bad.send(bad.codec_.encodeCommand(cmd(1)));
      EXPECT_EQ(bad.expectError(), ErrorCode::kNotConnected);
    }
  }

  void connectAs(RawDrivePeer& peer, const std::string& name) {
    DriveFeedbackFrame f;
    WireError e;
    HandshakeInfo h;
    HelloInfo hello;
    hello.client_name = name;
    peer.send(peer.codec_.encodeHello(hello));
    ASSERT_EQ(peer.receive(f, e, h), EmulatorMessageKind::kHandshake);
    EXPECT_EQ(h.joints.size(), 5u);
    EXPECT_EQ(h.joints[0].encoder_counts_per_rev, 1u << 20);
    EXPECT_EQ(h.joints[0].gear_ratio, 100.0);
    ASSERT_EQ(peer.receive(f, e, h), EmulatorMessageKind::kFeedback);
    EXPECT_EQ(f.sequence, 0u);
  }

  // Wrong joint count, NaN, out of range: refused; a good command applied, then stale.
  void expectBadCommandsRefused(RawDrivePeer& peer) {
    DriveFeedbackFrame f;
    WireError e;
    HandshakeInfo h;
    peer.send(peer.codec_.encodeCommand(cmd(1, 4)));
    EXPECT_EQ(peer.expectError(), ErrorCode::kWrongJointCount);
    DriveCommandFrame nan = cmd(1);
    nan.voltage[3] = std::nan("");
    peer.send(peer.codec_.encodeCommand(nan));
    EXPECT_EQ(peer.expectError(), ErrorCode::kNotFinite);
    DriveCommandFrame big = cmd(1);
    big.voltage[0] = 1e6;
    peer.send(peer.codec_.encodeCommand(big));
    EXPECT_EQ(peer.expectError(), ErrorCode::kOutOfRange);

    peer.send(peer.codec_.encodeCommand(cmd(1)));
    ASSERT_EQ(peer.receive(f, e, h), EmulatorMessageKind::kFeedback);
    EXPECT_EQ(f.sequence, 1u);
    EXPECT_EQ(f.drive_time_ns, 1'000'000);
    peer.send(peer.codec_.encodeCommand(cmd(1)));
    EXPECT_EQ(peer.expectError(), ErrorCode::kStaleSequence);
  }

  // A second controller is refused, and told who holds the lease.
  void expectSecondControllerRefused(RawDrivePeer& second) {
    HelloInfo hello;
    hello.client_name = "second";
    second.send(second.codec_.encodeHello(hello));
    DriveFeedbackFrame f2;
    WireError e2;
    HandshakeInfo h2;
    ASSERT_EQ(second.receive(f2, e2, h2), EmulatorMessageKind::kError);
    EXPECT_EQ(e2.code, ErrorCode::kLeaseHeld);
    EXPECT_NE(e2.message.find("first"), std::string::npos) << e2.message;
  }

  // The status after the test's inputs: what was applied, and every typed error sent,
  // counted by its code.
  void expectCounted() {
    session::SessionClient session(ctx_, session_);
    const auto s = session.status();
    EXPECT_EQ(s.commands_applied, 2u);
    EXPECT_EQ(s.commands_rejected, 4u);
    EXPECT_EQ(s.malformed_messages, shmDrive() ? 1u : 2u);
    const auto& errors = s.errors;
    EXPECT_EQ(errors[v3::ERROR_CODE_MALFORMED], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_UNKNOWN_MESSAGE], shmDrive() ? 0u : 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_NOT_CONNECTED], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_WRONG_JOINT_COUNT], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_NOT_FINITE], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_OUT_OF_RANGE], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_STALE_SEQUENCE], 1u);
    EXPECT_EQ(errors[v3::ERROR_CODE_LEASE_HELD], 1u);
    EXPECT_TRUE(s.controller_connected);
    EXPECT_EQ(s.controller_name, "first");
    EXPECT_EQ(s.step, 2u);
  }
};

TEST_P(DriveInput, BadDriveInputGetsTypedErrorsAndTheDaemonKeepsServing) {
  expectRefusedBeforeHello();
  RawDrivePeer peer(ctx_, drive_);
  ASSERT_NO_FATAL_FAILURE(connectAs(peer, "first"));
  ASSERT_NO_FATAL_FAILURE(expectBadCommandsRefused(peer));
  RawDrivePeer second(ctx_, drive_);
  ASSERT_NO_FATAL_FAILURE(expectSecondControllerRefused(second));

  // An oversized frame is dropped by ZeroMQ (ZMQ_MAXMSGSIZE) with the connection; over
  // shm:// no message can outgrow a ring slot, but a connect packet can: it is refused...
  RawDrivePeer huge(ctx_, drive_);
  huge.sendRaw(std::string(200 * 1024, 'x'));
  if (shmDrive()) {
    EXPECT_NE(huge.refusal().find("a connect packet bigger than"), std::string::npos)
        << huge.refusal();
  }

  // ...and the first controller is still served.
  DriveFeedbackFrame f;
  WireError e;
  HandshakeInfo h;
  peer.send(peer.codec_.encodeCommand(cmd(2)));
  ASSERT_EQ(peer.receive(f, e, h), EmulatorMessageKind::kFeedback);
  EXPECT_EQ(f.sequence, 2u);
  expectCounted();
}

INSTANTIATE_TEST_SUITE_P(Transports, DriveInput, ::testing::ValuesIn(kDriveTransports));

// An empty request, a NaN or negative payload, a reset of the wrong joint count.
void expectBadValuesRefused(session::SessionClient& session) {
  v3::SessionRequest empty;
  try {
    session.call(empty);
    FAIL() << "an empty request was answered as if valid";
  } catch (const session::SessionRefused& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnknownMessage);
  }
  EXPECT_THROW(session.setPayload(std::nan("")), session::SessionRefused);
  EXPECT_THROW(session.setPayload(-1.0), session::SessionRefused);
  v3::SessionRequest bad_reset;
  bad_reset.mutable_reset()->add_joint_position_rad(0.0);
  EXPECT_THROW(session.call(bad_reset), session::SessionRefused);
}

// Raw garbage on the session socket.
void expectGarbageMalformed(zmq::context_t& ctx, const std::string& endpoint) {
  zmq::socket_t raw = net::makeSocket(ctx, zmq::socket_type::dealer, net::sessionLimits());
  raw.connect(endpoint);
  ASSERT_TRUE(net::sendOnChannel(raw, Channel::kSession, std::string("\x0a\xff\xff\xff\xff", 5)));
  zmq::pollitem_t item{raw.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_EQ(zmq::poll(&item, 1, std::chrono::milliseconds(3000)), 1);
  zmq::message_t header, m;
  (void)net::receiveOnChannel(raw, header, m);
  v3::SessionReply r;
  ASSERT_TRUE(r.ParseFromArray(m.data(), static_cast<int>(m.size())));
  EXPECT_EQ(r.error().code(), v3::ERROR_CODE_MALFORMED);
}

void expectBadWrenchesRefused(session::SessionClient& session) {
  v3::WrenchProfile w;
  w.set_shape(v3::WrenchProfile::SHAPE_SINUSOID);
  w.mutable_force_n()->set_z(-20.0);
  EXPECT_THROW(session.setWrench(w), session::SessionRefused);  // a sinusoid of 0 Hz
  w.set_frequency_hz(2.0);
  w.mutable_force_n()->set_x(std::nan(""));
  EXPECT_THROW(session.setWrench(w), session::SessionRefused);
  w.mutable_force_n()->set_x(0.0);
  EXPECT_GE(session.setWrench(w), 0) << "accepted, from now on";
  w.set_link(6);  // the arm has 5 links
  EXPECT_THROW(session.setWrench(w), session::SessionRefused);
  w.set_link(2);
  w.mutable_point_in_link_m()->set_y(std::numeric_limits<double>::infinity());
  EXPECT_THROW(session.setWrench(w), session::SessionRefused);
  w.mutable_point_in_link_m()->set_y(0.0);
  w.set_shape(v3::WrenchProfile::SHAPE_STEPS);  // no step count, no step duration
  EXPECT_THROW(session.setWrench(w), session::SessionRefused);
  w.set_step_count(5);
  w.set_step_duration_s(1.5);
  EXPECT_GE(session.setWrench(w), 0);
}

void expectBadProbesRefused(session::SessionClient& session) {
  v3::SetProbeRequest probe;
  probe.set_enabled(true);
  probe.set_link(2);
  probe.mutable_axis()->set_z(std::nan(""));
  EXPECT_THROW(session.setProbe(probe), session::SessionRefused);
  probe.mutable_axis()->set_z(-1.0);
  probe.set_link(0);
  EXPECT_THROW(session.setProbe(probe), session::SessionRefused);
  probe.set_link(2);
  EXPECT_TRUE(session.setProbe(probe).allFinite()) << "its zero: the link point now";
}

// A fault without a catalogue, and a restore of bytes that are no snapshot.
void expectBadFaultsAndRestoreRefused(session::SessionClient& session) {
  v3::SessionRequest faults;
  faults.mutable_set_fault_schedule()->add_faults()->set_kind("drive.command_loss");
  try {
    session.call(faults);
    FAIL() << "a fault was scheduled without a catalogue";
  } catch (const session::SessionRefused& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnimplemented);
    EXPECT_NE(std::string(e.what()).find("drive.command_loss"), std::string::npos);
  }
  faults.mutable_set_fault_schedule()->clear_faults();
  EXPECT_EQ(session.call(faults).fault_schedule().scheduled(), 0u);  // clearing works
  v3::SessionRequest restore;
  restore.mutable_restore_snapshot()->set_state(std::string(4096, 'x'));
  try {
    session.call(restore);
    FAIL() << "a restore of bytes that are no snapshot";
  } catch (const session::SessionRefused& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("not an emulator snapshot"), std::string::npos);
  }
}

TEST_F(DaemonFixture, BadSessionRequestsGetTypedErrors) {
  session::SessionClient session(ctx_, session_);
  ASSERT_NO_FATAL_FAILURE(expectBadValuesRefused(session));
  ASSERT_NO_FATAL_FAILURE(expectGarbageMalformed(ctx_, session_));
  expectBadWrenchesRefused(session);
  expectBadProbesRefused(session);
  ASSERT_NO_FATAL_FAILURE(expectBadFaultsAndRestoreRefused(session));
  // Still serving, with the payload unchanged.
  EXPECT_EQ(session.status().payload_kg, 0.0);
  EXPECT_EQ(session.setPayload(2.2), 2.2);
  EXPECT_EQ(session.status().payload_kg, 2.2);
}

// A broken scenario is refused with the file and the key, and the daemon goes on
// serving the old one; a good one replaces it.
TEST_P(DriveInput, ABrokenScenarioIsRefusedAndTheOldOneServed) {
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(10000));
  const std::string before = session.status().emulator_config_path;
  EXPECT_NE(before.find("dobdpf.yaml"), std::string::npos) << before;
  const std::string src = HIL_SOURCE_DIR;
  std::ifstream in(src + "/configs/emulator/dobdpf.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string good_text = std::regex_replace(text.str(), std::regex("urdf: \\.\\./robots/"),
                                                   "urdf: " + src + "/configs/robots/");
  const std::string dir = scratchPath("scenario");
  std::filesystem::create_directories(dir);
  const std::string broken = dir + "/broken.yaml", good = dir + "/reloaded.yaml";
  std::ofstream(broken) << std::regex_replace(good_text, std::regex("watchdog_periods: 20"),
                                              "watchdog_periods: 20\nwatchdgo: 3");
  std::ofstream(good) << std::regex_replace(good_text, std::regex("payload:"),
                                            "# the same unit, loaded again\npayload:");
  v3::SessionRequest load;
  load.mutable_load_scenario()->set_emulator_config_path(broken);
  try {
    session.call(load);
    FAIL() << "a broken scenario was loaded";
  } catch (const session::SessionRefused& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find(broken), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("watchdgo"), std::string::npos) << e.what();
  }
  EXPECT_EQ(session.status().emulator_config_path, before);
  load.mutable_load_scenario()->set_emulator_config_path(good);
  EXPECT_EQ(session.call(load).scenario().joint_count(), 5u);
  EXPECT_EQ(session.status().emulator_config_path, good);
  EXPECT_EQ(session.status().step, 0u);
  // The new unit serves a controller on the same drive endpoint.
  auto c = ChildProcess::start({std::string(HIL_BIN_DIR) + "/hil-controller", "--drive", drive_,
                                "--program", src + "/tests/data/short_move.yaml"},
                               dir + "/controller.log");
  EXPECT_EQ(c.wait(std::chrono::minutes(1)).value_or(-1), 0);
}

TEST_F(DaemonFixture, HilctlAnswersAgainstADaemonItDidNotStart) {
  const std::string hilctl = std::string(HIL_BIN_DIR) + "/hilctl";
  const std::string out = scratchPath("hilctl.txt");
  auto run = [&](const std::vector<std::string>& args) {
    std::vector<std::string> argv{hilctl, "--emulator", session_, "--json"};
    argv.insert(argv.end(), args.begin(), args.end());
    auto p = ChildProcess::start(argv, out);
    return p.wait(std::chrono::milliseconds(10000)).value_or(-1);
  };
  EXPECT_EQ(run({"payload", "2.2"}), 0);
  EXPECT_EQ(run({"reset"}), 0);
  EXPECT_EQ(run({"truth"}), 0);
  EXPECT_EQ(run({"wrench", "--shape", "square", "--force", "0,0,-20", "--frequency", "1"}), 0);
  EXPECT_EQ(run({"status"}), 0);
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"payload_kg\":2.2"), std::string::npos) << text;
  EXPECT_NE(text.find("\"joint_count\":5"), std::string::npos) << text;
  EXPECT_NE(text.find("\"commands_lost\":0"), std::string::npos) << "counters as numbers: " << text;
  EXPECT_NE(run({"payload", "-3"}), 0);
  // A force profile from a CSV file (a header line, then t_s,fx,fy,fz).
  const std::string csv = out + ".wrench.csv";
  std::ofstream(csv) << "t_s,fx_n,fy_n,fz_n\n0,0,0,0\n0.5,0,0,-20\n1.0,0,0,0\n";
  EXPECT_EQ(run({"wrench", "--csv", csv}), 0);
  std::ofstream(csv) << "t_s,fx_n,fy_n,fz_n\n0,0,0,0\n0.5,0,0,-20\n0.2,0,0,0\n";
  EXPECT_NE(run({"wrench", "--csv", csv}), 0);  // times going back
  std::ofstream(csv) << "t_s,fx_n,fy_n,fz_n\n0,0,0,0\n0.5,zero\n";
  EXPECT_NE(run({"wrench", "--csv", csv}), 0);  // not numbers
  // No daemon there: a one-line reason and a non-zero exit, not a hang.
  auto p = ChildProcess::start(
      {hilctl, "--emulator", "ipc:///tmp/hil-test-nobody", "--timeout-ms", "300", "status"}, out);
  EXPECT_EQ(p.wait(std::chrono::milliseconds(5000)).value_or(-1), 1);
}

TEST_F(DaemonFixture, ShutsDownCleanlyOnSigterm) {
  daemon_.signal(SIGTERM);
  EXPECT_EQ(daemon_.wait(std::chrono::milliseconds(3000)).value_or(-1), 0);
  std::ifstream in(log_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("stopped"), std::string::npos);
}

}  // namespace
}  // namespace hil::test
