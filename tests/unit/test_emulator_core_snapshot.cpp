// EmulatorCore::snapshot/restore without sockets: a snapshot taken mid-run and restored
// into a fresh core gives the same feedback, bit for bit, as the original core over the
// periods that follow, with every stateful part busy across the snapshot: the elastic
// plant (dobdpf) or the rigid one with armature (planar 2-link), the drive channel's
// latency, jitter and burst losses, the feedback delay line, an encoder losing counts, a
// latched drive fault and a stuck drive output, tracker noise, occlusion and jittered
// samples in flight (their queue), the accelerometer's noise and drift, a probe, a
// payload and a wrench. What the window checks is what each part decides: were one
// left out of the snapshot, the restored core would begin from its reset value for it
// and the comparison below would fail within the window (the asserts on the original
// run make sure each part is at work in it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"

namespace hil::emu {
namespace {

FaultSpecText fault(const std::string& kind, double at_s, double duration_s,
                    std::map<std::string, double> params = {}, double period_s = 0.0) {
  FaultSpecText f;
  f.kind = kind;
  f.at_time_ns = std::llround(at_s * 1e9);
  f.duration_s = duration_s;
  f.period_s = period_s;
  f.parameters = std::move(params);
  return f;
}

// The snapshot is taken at 1.5 s; every fault is active across it or acts after it.
FaultScheduleText schedule(bool trackers, bool accelerometers) {
  FaultScheduleText s{77, {}};
  s.faults = {
      fault("channel.burst_loss", 0.2, 3.0, {{"p_good_to_bad", 0.05}, {"p_bad_to_good", 0.3}}),
      fault("channel.feedback_delay", 1.3, 0.4, {{"periods", 3}, {"jitter_periods", 2}}),
      fault("encoder.missed_counts", 0.3, 3.0, {{"joint", 2}, {"fraction", 0.3}}),
      fault("drive.fault", 1.0, 0.0, {{"joint", 1}}),
      fault("drive.stuck_output", 1.45, 0.2, {{"joint", 2}}),
  };
  if (trackers) {
    s.faults.push_back(fault("tracker.noise", 0.5, 3.0, {{"std_m", 2e-4}}));
    s.faults.push_back(fault("tracker.occlusion", 1.45, 0.01, {{"tracker", 1}}, 0.03));
  }
  if (accelerometers) {
    s.faults.push_back(fault("accel.drift", 1.0, 3.0, {{"accel", 1}, {"x_mps2_per_s", 0.5}}));
  }
  return s;
}

EmulatorConfig config(const std::string& file) {
  EmulatorConfig c = loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/" + file);
  c.latency = {1, 1, 1, 1, 5};  // commands and feedback late by 1-2 periods, seeded
  return c;
}

DriveCommandFrame command(const EmulatorCore& core, uint64_t seq) {
  DriveCommandFrame c;
  c.sequence = seq;
  c.enable = true;
  c.joint_count = core.dof();
  c.interface = core.commandInterface();
  for (int i = 0; i < core.dof(); ++i) {
    const double u = std::sin(0.004 * static_cast<double>(seq) + i);
    c.voltage[static_cast<size_t>(i)] = 0.8 * u;
    c.torque_permille[static_cast<size_t>(i)] = static_cast<int32_t>(std::lround(150.0 * u));
  }
  return c;
}

// Bit for bit, field by field (padding bytes are not compared).
std::string difference(const DriveFeedbackFrame& a, const DriveFeedbackFrame& b) {
  if (a.sequence != b.sequence || a.drive_time_ns != b.drive_time_ns) return "header";
  if (a.joint_count != b.joint_count || a.encoder_counts != b.encoder_counts) return "encoders";
  if (a.status != b.status || a.fault_word != b.fault_word) return "status";
  if (a.sensor_count != b.sensor_count) return "sensor count";
  for (size_t k = 0; k < static_cast<size_t>(a.sensor_count); ++k) {
    const SensorSample &x = a.sensors[k], &y = b.sensors[k];
    if (x.valid != y.valid || x.sample_time_ns != y.sample_time_ns ||
        x.value_count != y.value_count ||
        std::memcmp(x.values.data(), y.values.data(), sizeof(double) * kMaxSensorValues) != 0) {
      return "sensor " + std::to_string(k + 1);
    }
  }
  return {};
}

// A core set up as a session would: payload, wrench, probe (if the scenario has one), the
// fault schedule.
void setUp(EmulatorCore& core, const FaultScheduleText& faults) {
  WireError e;
  ASSERT_TRUE(core.setFaultSchedule(faults, e)) << e.message;
  core.reset({});
  WireError payload_error;
  ASSERT_TRUE(core.setPayload(1.5, payload_error));
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kSinusoid;
  w.force_n = {4.0, 0.0, -3.0};
  w.frequency_hz = 3.0;
  ASSERT_TRUE(core.setWrench(w, e)) << e.message;
  ProbeSetting p;
  p.enabled = true;
  p.link = core.dof() - 1;
  p.point_in_link = {0.0, 0.0, 0.02};
  p.range_m = 0.1;
  p.noise_m = 1e-6;
  Eigen::Vector3d target;
  (void)core.setProbe(p, target, e);  // the 2-link arm has no probe
}

struct Scenario {
  const char* file;
  bool trackers, accelerometers;
};

class SnapshotTest : public testing::TestWithParam<Scenario> {};

TEST_P(SnapshotTest, ARestoredCoreGoesOnBitForBitWithFaultsNoiseTrackerAndPayload) {
  const Scenario sc = GetParam();
  const FaultScheduleText faults = schedule(sc.trackers, sc.accelerometers);
  EmulatorCore original(config(sc.file));
  setUp(original, faults);
  const uint64_t before = 1'500'000'000 / original.config().plant.period_ns;
  uint64_t seq = 1;
  for (; seq <= before; ++seq) {
    original.accept(command(original, seq));
    (void)original.advance();
  }
  const std::vector<uint8_t> snap = original.snapshot();
  const uint64_t lost_before = original.commandsLost();

  // A fresh core of the same config with the same schedule set (as a replay's daemon is),
  // freshly reset: nothing of the original run but the snapshot.
  EmulatorCore restored(config(sc.file));
  WireError e;
  ASSERT_TRUE(restored.setFaultSchedule(faults, e)) << e.message;
  ASSERT_TRUE(restored.restore(snap, e)) << e.message;
  EXPECT_EQ(restored.state(), original.state());
  EXPECT_EQ(restored.snapshot(), snap) << "a restored core snapshots to the same bytes";

  // The recorder's buffer, reserved once: a snapshot in any period fits it.
  std::vector<uint8_t> buffer;
  buffer.reserve(original.snapshotCapacity());
  const uint8_t* const reserved = buffer.data();
  size_t largest = 0;

  const uint64_t window = 600 * 1'000'000 / original.config().plant.period_ns;
  std::set<int64_t> sample_times;
  int delayed = 0;
  for (uint64_t k = 0; k < window; ++k, ++seq) {
    original.accept(command(original, seq));
    restored.accept(command(restored, seq));
    const DriveFeedbackFrame& a = original.advance();
    const DriveFeedbackFrame& b = restored.advance();
    ASSERT_EQ(difference(a, b), "") << "period " << k + 1 << " after the snapshot";
    ASSERT_EQ(restored.state(), original.state()) << "period " << k + 1;
    original.snapshotInto(buffer);
    ASSERT_EQ(buffer.data(), reserved) << "period " << k + 1 << ": the buffer grew";
    largest = std::max(largest, buffer.size());
    sample_times.insert(a.sensors[0].sample_time_ns);
    delayed += a.drive_time_ns < original.state().time_ns ? 1 : 0;
  }
  // Each part was at work in the window (else the comparison would prove nothing of it).
  EXPECT_GT(original.commandsLost(), lost_before) << "burst losses after the snapshot";
  EXPECT_GT(delayed, 0) << "frames from the delay line";
  EXPECT_NE(original.faultWord(), 0u) << "the latched drive fault";
  EXPECT_GT(sample_times.size(), 20u) << "the first sensor's samples go on";
  EXPECT_EQ(original.payload(), 1.5);
  EXPECT_EQ(restored.flange().position, original.flange().position);
  EXPECT_GT(largest, snap.size()) << "the queues were fuller than at the snapshot";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SnapshotTest,
                         testing::Values(Scenario{"dobdpf.yaml", true, false},
                                         Scenario{"planar_2link.yaml", false, true}),
                         [](const auto& p) {
                           return std::string(p.param.trackers ? "Elastic5Dof" : "Rigid2Link");
                         });

TEST(Snapshot, ARestoreThatDoesNotFitIsRefusedAndChangesNothing) {
  EmulatorCore core(config("dobdpf.yaml"));
  const FaultScheduleText faults = schedule(true, false);
  setUp(core, faults);
  for (uint64_t s = 1; s <= 50; ++s) {
    core.accept(command(core, s));
    (void)core.advance();
  }
  std::vector<uint8_t> snap = core.snapshot();
  EmulatorCore other(config("dobdpf.yaml"));
  const std::vector<uint8_t> fresh = other.snapshot();
  WireError e;
  EXPECT_FALSE(other.restore(snap, e)) << "no fault schedule set";
  EXPECT_NE(e.message.find("set the same fault schedule first"), std::string::npos) << e.message;
  FaultScheduleText reseeded = faults;
  reseeded.seed += 1;
  ASSERT_TRUE(other.setFaultSchedule(reseeded, e));
  EXPECT_FALSE(other.restore(snap, e)) << "the same faults, another seed";
  EXPECT_NE(e.message.find("another fault schedule"), std::string::npos) << e.message;
  ASSERT_TRUE(other.setFaultSchedule(faults, e));
  const std::vector<uint8_t> armed = other.snapshot();

  std::vector<uint8_t> damaged = snap;
  damaged[damaged.size() / 2] ^= 0x01;
  EXPECT_FALSE(other.restore(damaged, e));
  EXPECT_NE(e.message.find("damaged"), std::string::npos) << e.message;
  std::vector<uint8_t> newer = snap;
  newer[8] = static_cast<uint8_t>(EmulatorCore::kSnapshotVersion + 1);  // the version field
  EXPECT_FALSE(other.restore(newer, e));
  EXPECT_NE(e.message.find("format"), std::string::npos) << e.message;
  EXPECT_FALSE(other.restore(std::span<const uint8_t>(snap).first(20), e));
  EXPECT_EQ(e.code, ErrorCode::kInvalidArgument);
  EmulatorCore two_link(config("planar_2link.yaml"));
  EXPECT_FALSE(two_link.restore(snap, e));
  EXPECT_NE(e.message.find("5 joints"), std::string::npos) << e.message;
  EXPECT_EQ(other.snapshot(), armed) << "nothing changed by the refusals";
  EXPECT_NE(armed, fresh);
  EXPECT_TRUE(other.restore(snap, e)) << e.message;
}

}  // namespace
}  // namespace hil::emu
