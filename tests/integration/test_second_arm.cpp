// A second arm through the same binaries: the 2-link rigid arm with its accelerometer
// (configs/emulator/planar_2link.yaml) served by hil-emulator, driven by hil-controller
// with a joint PD and the numeric IK, its sensors described in the handshake.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "daemon_fixture.h"
#include "hilctl/controller_log.h"
#include "raw_drive_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

class SecondArm : public OverDriveTransports<> {
 protected:
  std::vector<std::string> extraArgs() const override {
    return {"--config", kSrc + "/configs/emulator/planar_2link.yaml"};
  }
};

TEST_P(SecondArm, TheHandshakeDescribesItsJointsAndItsAccelerometer) {
  RawDrivePeer peer(ctx_, drive_);
  HandshakeInfo hs;
  ASSERT_TRUE(peer.hello("looker", &hs));
  EXPECT_EQ(hs.joints.size(), 2u);
  EXPECT_EQ(hs.control_period_ns, 10'000'000);
  EXPECT_EQ(hs.joints[0].encoder_counts_per_rev, 8192u);
  ASSERT_EQ(hs.sensors.size(), 1u);
  EXPECT_EQ(hs.sensors[0].kind, "accelerometer");
  EXPECT_EQ(hs.sensors[0].name, "tip");
  EXPECT_EQ(hs.sensors[0].mounted_on, "link2");
  EXPECT_EQ(hs.sensors[0].channels, (std::vector<std::string>{"x", "z"}));
  EXPECT_EQ(hs.sensors[0].units[0], "m/s^2");
  // Digital torque drives (the paper's CAN actuators): a voltage command is refused with
  // the reason, per mille within the INT16 is taken, and the daemon keeps serving.
  EXPECT_EQ(hs.command_interface, CommandInterface::kDigitalTorque);
  EXPECT_EQ(hs.joints[0].max_torque_permille, 2500u);
  DriveCommandFrame c;
  c.sequence = 1;
  c.joint_count = 2;
  c.voltage = {1.0, 1.0};
  DriveFeedbackFrame fb;
  WireError err;
  ASSERT_EQ(peer.step(c, fb, err), EmulatorMessageKind::kError);
  EXPECT_EQ(err.code, ErrorCode::kInvalidArgument);
  EXPECT_NE(err.message.find("digital torque"), std::string::npos) << err.message;
  c.interface = CommandInterface::kDigitalTorque;
  c.torque_permille = {40000, 0};
  ASSERT_EQ(peer.step(c, fb, err), EmulatorMessageKind::kError);
  EXPECT_EQ(err.code, ErrorCode::kOutOfRange);
  c.torque_permille = {120, -80};
  EXPECT_EQ(peer.step(c, fb, err), EmulatorMessageKind::kFeedback) << err.message;
  peer.goodbye();
  // Another protocol version is refused with both named.
  RawDrivePeer old(ctx_, drive_);
  HelloInfo hello;
  hello.protocol_version = 1;
  old.send(old.codec_.encodeHello(hello));
  DriveFeedbackFrame f;
  WireError e;
  HandshakeInfo h;
  ASSERT_EQ(old.receive(f, e, h), EmulatorMessageKind::kError);
  EXPECT_EQ(e.code, ErrorCode::kProtocolMismatch);
  EXPECT_NE(e.message.find("protocol 3, client 1"), std::string::npos) << e.message;
}

TEST_P(SecondArm, APdProgramRunsThroughTheSameBinariesAndTheAccelerometerReadsGravity) {
  const std::string dir = scratchPath("planar");
  std::filesystem::create_directories(dir);
  const int code =
      ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--config",
                           kSrc + "/configs/controller/planar_2link_pd.yaml", "--program",
                           kSrc + "/configs/experiments/planar_2link_moves.yaml", "--log",
                           dir + "/run.csv", "--summary", dir + "/run.json"},
                          dir + "/run.log")
          .wait(std::chrono::minutes(2))
          .value_or(-1);
  ASSERT_EQ(code, 0) << slurp(dir + "/run.log");
  // Back at its start point (the PD leaves the friction's share of error).
  session::SessionClient s(ctx_, session_);
  const auto truth = s.groundTruth(false, 0, 1);
  ASSERT_EQ(truth.samples.size(), 1u);
  const Eigen::Vector3d& p = truth.samples[0].flange_position_m;
  EXPECT_NEAR(p.x(), 0.32, 3e-3);
  EXPECT_NEAR(p.z(), 0.196, 3e-3);
  EXPECT_NEAR(p.y(), 0.0, 1e-9) << "the arm stays in its plane";
  EXPECT_EQ(s.status().joint_count, 2u);
  // The hand's accelerometer at rest reads the specific force of gravity, |f| = g, in
  // its own axes; its bias is a few hundredths of a m/s^2.
  const client::ControllerLog log = client::readControllerLog(dir + "/run.csv");
  std::ifstream in(dir + "/run.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("tip_valid,tip_time_ns,tip_x_m_s2,tip_z_m_s2"), std::string::npos)
      << header;
  std::string first;
  std::getline(in, first);
  std::vector<double> cells;
  std::stringstream ss(first);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(std::stod(c));
  ASSERT_GE(cells.size(), 4u);
  const double fx = cells[cells.size() - 2], fz = cells.back();
  EXPECT_NEAR(std::hypot(fx, fz), 9.81, 0.1) << fx << " " << fz;
  EXPECT_EQ(log.joints, 2);
  EXPECT_GT(log.time_ns.size(), 300u);
}

INSTANTIATE_TEST_SUITE_P(Transports, SecondArm, ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
