// The bridge's YAML: the shipped files load, and each kind of mistake is refused with
// the file and the key it is at.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "bridge_test_support.h"
#include "hil/util/config_error.h"
#include "scratch.h"

namespace hil::bridge::test {
namespace {

TEST(BridgeConfig, TheExampleDescribesTheDobDpfTestbedOnComediAndFakeIsItsWiringOnAPlant) {
  const BridgeConfig c = fakeConfig("example.yaml");
  EXPECT_EQ(c.backend, BackendKind::kComedi);
  EXPECT_EQ(c.robot_name, "dobdpf_5dof");
  ASSERT_EQ(c.joints.size(), 5u);
  EXPECT_EQ(c.joints[4].analog_out.channel, 4);
  EXPECT_EQ(c.joints[0].counts_per_rev, 1048576u);
  EXPECT_FALSE(c.estop.active_high) << "an open chain (a broken wire) reads as pressed";
  EXPECT_EQ(c.control_period_ns, 1'000'000);
  const BridgeConfig f = fakeConfig("fake.yaml");
  EXPECT_EQ(f.backend, BackendKind::kFake);
  EXPECT_EQ(f.joints[2].brake_release.at.channel, c.joints[2].brake_release.at.channel);
  EXPECT_DOUBLE_EQ(f.fake.start_rad[1], 1.47254);
  EXPECT_EQ(fakeConfig("fake_lockstep.yaml").timing_mode, TimingMode::kLockstep);
}

class BridgeConfigRefusal : public ::testing::Test {
 protected:
  // The example with `from` replaced by `to` (once), written beside it, and the error
  // it is refused with.
  std::string refusal(const std::string& from, const std::string& to) {
    const std::string dir = std::string(HIL_SOURCE_DIR) + "/configs/bridge/";
    std::ifstream in(dir + "example.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    path_ = std::filesystem::path(hil::test::scratchPath("bridge-config.yaml"));
    std::ofstream(path_) << text;
    try {
      loadBridgeConfig(path_.string());
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_;
};

TEST_F(BridgeConfigRefusal, ZeroCountsAndTheSessionEndpointAreReadWhenGivenAndDefaultedWhenNot) {
  EXPECT_EQ(refusal("counts_per_rev: 1048576, direction: 1, index: false}",
                    "counts_per_rev: 1048576, direction: 1, index: false, zero_counts: -42}"),
            "(accepted)");
  const BridgeConfig c = loadBridgeConfig(path_.string());
  EXPECT_EQ(c.joints[0].zero_counts, -42);
  EXPECT_FALSE(c.joints[1].zero_counts.has_value()) << "without it the start pose is the zero";
  EXPECT_EQ(refusal("watchdog_periods: 20 ",
                    "session_endpoint: tcp://127.0.0.1:5599\nwatchdog_periods: 20 "),
            "(accepted)");
  EXPECT_EQ(loadBridgeConfig(path_.string()).session_endpoint, "tcp://127.0.0.1:5599");
  EXPECT_EQ(fakeConfig("example.yaml").session_endpoint, "ipc:///tmp/hil-bridge-session");
}

TEST_F(BridgeConfigRefusal, EachMistakeNamesTheFileAndTheKey) {
  const std::string file = "-bridge-config.yaml";
  const struct {
    std::string from, to, key;
  } cases[] = {
      {"backend: comedi ", "backend: labview ", "backend"},
      {"timing: realtime", "timing: lockstep", "timing"},  // hardware needs its own clock
      {"watchdog_periods: 20 ", "watchdog_periods: 0 ", "watchdog_periods"},
      {"estop: {subdevice: 2, channel: 15, active: low}",
       "estop: {subdevice: 2, channel: 15, active: sideways}", "estop.active"},
      {"range_v: 10.0}", "range_v: 5.0}", "joints[0].analog_out.range_v"},
      {"counts_per_rev: 1048576, direction: 1,", "counts_per_rev: 1048576, direction: 0,",
       "joints[0].encoder.direction"},
      {"    enable: {subdevice: 2, channel: 0, active: high}",
       "    enable: {subdevice: 2, chanel: 0, active: high}", "joints[0].enable"},
      {"rated_torque_nm: 2.39           # SGMAV-08A: 2.39 N m at +10 V", "rated_torque_nm: -1",
       "joints[0].rated_torque_nm"},
      {"robot_name: dobdpf_5dof", "robot_name: dobdpf_5dof\nsped: 3", "sped"},
      {"counts_per_rev: 1048576, direction: 1, index: false}",
       "counts_per_rev: 1048576, direction: 1, index: false, zero_counts: 1.5}",
       "joints[0].encoder.zero_counts"},
      {"counts_per_rev: 1048576, direction: 1, index: false}",
       "counts_per_rev: 1048576, direction: 1, index: false, zero_counts: 999999999999999}",
       "joints[0].encoder.zero_counts"},
      {"watchdog_periods: 20 ", "session_endpoint: /tmp/s\nwatchdog_periods: 20 ",
       "session_endpoint"},
  };
  for (const auto& c : cases) {
    const std::string why = refusal(c.from, c.to);
    EXPECT_NE(why.find(file), std::string::npos) << c.to << ": " << why;
    EXPECT_NE(why.find(c.key), std::string::npos) << c.to << ": " << why;
  }
}

}  // namespace
}  // namespace hil::bridge::test
