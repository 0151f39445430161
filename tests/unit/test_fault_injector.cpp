// The fault catalogue and the seeded injector in the emulator core, without sockets:
// each fault's defined effect, the watchdog's reaction time and its three reactions,
// the fault word and its explicit reset, and bit-identical faults for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <filesystem>
#include <fstream>
#include "hil/emu/config/emulator_config.h"
#include "scratch.h"

#include "hil/emu/server/emulator_core.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/faults/fault_schedule_file.h"
#include "hil/util/config_error.h"

namespace hil::emu {
namespace {

constexpr int64_t kPeriodNs = 1'000'000;

EmulatorConfig config() {
  return loadEmulatorConfig(std::string(HIL_SOURCE_DIR) + "/configs/emulator/dobdpf.yaml");
}

FaultSpecText fault(const std::string& kind, double at_s, double duration_s,
                    std::map<std::string, double> params = {}) {
  FaultSpecText f;
  f.kind = kind;
  f.at_time_ns = std::llround(at_s * 1e9);
  f.duration_s = duration_s;
  f.parameters = std::move(params);
  return f;
}

void arm(EmulatorCore& core, std::vector<FaultSpecText> faults, uint64_t seed = 1) {
  WireError e;
  ASSERT_TRUE(core.setFaultSchedule({seed, std::move(faults)}, e)) << e.message;
}

DriveCommandFrame command(uint64_t seq, double v = 0.0, bool enable = true) {
  DriveCommandFrame c;
  c.sequence = seq;
  c.enable = enable;
  c.joint_count = 5;
  for (size_t i = 0; i < 5; ++i) c.voltage[i] = v;
  return c;
}

// Lockstep: one command per period, sequence 1.., the feedback of each.
std::vector<DriveFeedbackFrame> run(EmulatorCore& core, int periods, double v = 0.0,
                                    uint64_t first = 1) {
  std::vector<DriveFeedbackFrame> out;
  for (int k = 0; k < periods; ++k) {
    core.accept(command(first + static_cast<uint64_t>(k), v));
    out.push_back(core.advance());
  }
  return out;
}

bool same(const DriveFeedbackFrame& a, const DriveFeedbackFrame& b) {
  return a.sequence == b.sequence && a.drive_time_ns == b.drive_time_ns &&
         a.encoder_counts == b.encoder_counts && a.status == b.status &&
         a.fault_word == b.fault_word && a.sensors[0].valid == b.sensors[0].valid &&
         a.sensors[0].sample_time_ns == b.sensors[0].sample_time_ns &&
         a.sensors[0].values == b.sensors[0].values;
}

TEST(FaultCatalogue, ChecksKindsParametersAndTiming) {
  FaultSpec s;
  WireError e;
  for (const auto& k : faultCatalogue()) {
    EXPECT_TRUE(makeFaultSpec(fault(k.name, 0, 0), "f", s, e)) << k.name << ": " << e.message;
    EXPECT_EQ(s.kind, k.kind);
  }
  EXPECT_FALSE(makeFaultSpec(fault("drive.melt", 0, 0), "f", s, e));
  EXPECT_EQ(e.code, ErrorCode::kUnimplemented);
  EXPECT_NE(e.message.find("channel.loss"), std::string::npos) << "lists the known kinds";
  EXPECT_FALSE(makeFaultSpec(fault("channel.loss", 0, 0, {{"probabilty", 1}}), "f", s, e));
  EXPECT_EQ(e.code, ErrorCode::kInvalidArgument);
  EXPECT_NE(e.message.find("probabilty"), std::string::npos) << e.message;
  EXPECT_FALSE(makeFaultSpec(fault("channel.loss", 0, 0, {{"probability", 1.5}}), "f", s, e));
  EXPECT_FALSE(makeFaultSpec(fault("encoder.stuck", 0, 0, {{"joint", 1.5}}), "f", s, e));
  EXPECT_FALSE(makeFaultSpec(fault("encoder.stuck", 0, 0, {{"joint", NAN}}), "f", s, e));
  FaultSpecText both = fault("drive.estop", 1, 0);
  both.at_sequence = 5;
  EXPECT_FALSE(makeFaultSpec(both, "f", s, e));
  FaultSpecText periodic = fault("drive.estop", 0, 0.5);
  periodic.period_s = 0.5;
  EXPECT_FALSE(makeFaultSpec(periodic, "f", s, e)) << "duration must be shorter than period";
  // Joint and tracker numbers are checked against the robot.
  EmulatorCore core(config());
  FaultSchedule sched;
  ASSERT_TRUE(makeFaultSchedule({1, {fault("drive.fault", 0, 0, {{"joint", 6}})}}, sched, e));
  EXPECT_FALSE(core.setFaultSchedule({1, {fault("drive.fault", 0, 0, {{"joint", 6}})}}, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
  // T1-T4 are its four tracker samples; it has no accelerometer.
  EXPECT_TRUE(core.setFaultSchedule({1, {fault("tracker.stale", 0, 0, {{"tracker", 4}})}}, e));
  EXPECT_FALSE(core.setFaultSchedule({1, {fault("tracker.stale", 0, 0, {{"tracker", 5}})}}, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
  EXPECT_FALSE(core.setFaultSchedule({1, {fault("accel.stuck", 0, 0, {{"accel", 1}})}}, e));
  EXPECT_NE(e.message.find("does not have"), std::string::npos) << e.message;
}

TEST(FaultCatalogue, TheExampleSchedulesLoadAndABrokenOneNamesFileAndKey) {
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(HIL_SOURCE_DIR) + "/configs/faults")) {
    const FaultScheduleText t = loadFaultSchedule(f.path().string());
    FaultSchedule s;
    WireError e;
    EXPECT_TRUE(makeFaultSchedule(t, s, e)) << f.path() << ": " << e.message;
    EXPECT_FALSE(s.faults.empty());
  }
  const std::string broken = hil::test::scratchPath("broken-faults.yaml");
  std::ofstream(broken) << "faults:\n  - {kind: channel.delay, at_s: 1, periods: 500}\n";
  try {
    (void)loadFaultSchedule(broken);
    ADD_FAILURE() << "accepted 500 periods of delay";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(broken), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("faults[0].periods"), std::string::npos) << e.what();
  }
}

TEST(FaultInjection, WatchdogReactsAtItsLimitWhenTheChannelLosesEveryCommand) {
  EmulatorConfig cfg = config();
  cfg.watchdog_periods = 20;
  EmulatorCore core(cfg);
  FaultSpecText loss = fault("channel.loss", 0, 0.030, {{"probability", 1.0}});
  loss.at_time_ns = 0;
  loss.at_sequence = 11;
  arm(core, {loss});
  const auto fb = run(core, 80);
  int first_lost = -1, tripped = -1;
  for (int k = 0; k < 80; ++k) {
    const auto& f = fb[static_cast<size_t>(k)];
    if (first_lost < 0 && f.sequence != static_cast<uint64_t>(k + 1)) first_lost = k;
    if (tripped < 0 && (f.status[0] & status_bit::kWatchdog)) tripped = k;
  }
  ASSERT_EQ(first_lost, 10);
  ASSERT_GT(tripped, 0);
  // The 20th period without a command is the first without torque: limit, not limit + 1.
  EXPECT_EQ(tripped - first_lost + 1, 20);
  EXPECT_NE(fb[static_cast<size_t>(tripped)].status[1] & status_bit::kBrake, 0u) << "torque off";
  EXPECT_EQ(fb[static_cast<size_t>(tripped)].fault_word, fault_bit::kWatchdog);
  EXPECT_EQ(core.commandsLost(), 30u);
  // Commands arrive again after 30 ms, but only an explicit reset re-enables.
  EXPECT_FALSE(core.drivesEnabled());
  EXPECT_NE(fb.back().fault_word & fault_bit::kWatchdog, 0u);
  DriveCommandFrame reset = command(81);
  reset.fault_reset = true;
  core.accept(reset);
  const auto& after = core.advance();
  EXPECT_EQ(after.fault_word, 0u);
  EXPECT_TRUE(core.drivesEnabled());
  EXPECT_NEAR(core.commandSuccessRate(), 51.0 / 81.0, 1e-12);  // 30 of the 81 periods lost
}

TEST(FaultInjection, WatchdogReactionsTorqueOffQuickStopHoldLast) {
  auto trip = [](WatchdogReaction r, std::vector<DriveFeedbackFrame>& fb) {
    EmulatorConfig cfg = config();
    cfg.watchdog_periods = 5;
    cfg.watchdog_reaction = r;
    cfg.quick_stop_s = 0.05;
    auto core = std::make_unique<EmulatorCore>(cfg);
    FaultSpecText loss = fault("channel.loss", 0.1, 1.0, {{"probability", 1.0}});
    arm(*core, {loss});
    fb = run(*core, 300, 2.0);  // +2 V on every joint: the arm moves
    return core;
  };
  std::vector<DriveFeedbackFrame> off, quick, hold;
  const auto c_off = trip(WatchdogReaction::kTorqueOff, off);
  const auto c_quick = trip(WatchdogReaction::kQuickStop, quick);
  const auto c_hold = trip(WatchdogReaction::kHoldLast, hold);
  const size_t at_trip = 100 + 4;  // the 5th lost period
  for (const auto* fb : {&off, &quick, &hold}) {
    EXPECT_EQ((*fb)[at_trip - 1].status[0] & status_bit::kWatchdog, 0u);
    EXPECT_NE((*fb)[at_trip].status[0] & status_bit::kWatchdog, 0u);
  }
  EXPECT_NE(off[at_trip].status[0] & status_bit::kBrake, 0u);
  // Quick stop: powered for quick_stop_s (50 periods) while the motors brake, then off.
  EXPECT_EQ(quick[at_trip + 10].status[0] & status_bit::kBrake, 0u);
  EXPECT_NE(quick[at_trip + 10].status[0] & status_bit::kEnabled, 0u);
  EXPECT_NE(quick[at_trip + 51].status[0] & status_bit::kBrake, 0u);
  // Hold last: the drives keep the last output; the fault word still says watchdog.
  EXPECT_NE(hold.back().status[0] & status_bit::kEnabled, 0u);
  EXPECT_EQ(hold.back().status[0] & status_bit::kBrake, 0u);
  EXPECT_EQ(hold.back().fault_word, fault_bit::kWatchdog);
  EXPECT_GT(std::abs(c_hold->state().motor_torque[1]), 0.1);
  // The motor speed at the end of the ramp, against that at the trip.
  EXPECT_LT(std::abs(c_quick->state().phid[1]), 1e-3);
}

// hold_last keeps the output the drives had at the trip: commands that come back later,
// or a new controller session, do not take the drives over without a fault reset.
TEST(FaultInjection, HoldLastHoldsTheOutputAtTheTripUntilAResetOrANewSession) {
  EmulatorConfig cfg = config();
  cfg.watchdog_periods = 5;
  cfg.watchdog_reaction = WatchdogReaction::kHoldLast;
  EmulatorCore core(cfg);
  arm(core, {fault("channel.loss", 0.1, 0.01, {{"probability", 1.0}})});
  run(core, 100, 2.0);
  const auto after = run(core, 50, -3.0, 101);  // lost, tripped, then -3 V arrives again
  EXPECT_NE(after.back().fault_word & fault_bit::kWatchdog, 0u);
  EXPECT_TRUE(core.drivesEnabled());
  const double held = core.state().motor_torque[0];
  EXPECT_GT(held, 0.0) << "the +2 V of the trip, not the -3 V that followed";
  core.beginSession();  // a new Hello: drives off, the fault still latched
  core.accept(command(1, -3.0));
  EXPECT_NE(core.advance().fault_word & fault_bit::kWatchdog, 0u);
  EXPECT_FALSE(core.drivesEnabled());
  DriveCommandFrame reset = command(2, -3.0);
  reset.fault_reset = true;
  core.accept(reset);
  EXPECT_EQ(core.advance().fault_word, 0u);
  EXPECT_TRUE(core.drivesEnabled());
  EXPECT_LT(core.state().motor_torque[0], 0.0) << "after the reset the drives follow again";
}

TEST(FaultInjection, BurstLossComesInLongerRunsThanRandomLossOfTheSameRate) {
  auto mean_run = [](const FaultSpecText& f) {
    EmulatorConfig cfg = config();
    cfg.watchdog_periods = 100000;
    EmulatorCore core(cfg);
    arm(core, {f}, 5);
    const auto fb = run(core, 20000, 0.0);
    int lost = 0, runs = 0;
    bool in_run = false;
    for (size_t k = 0; k < fb.size(); ++k) {
      const bool l = fb[k].sequence != k + 1;
      lost += l ? 1 : 0;
      runs += l && !in_run ? 1 : 0;
      in_run = l;
    }
    return std::pair<double, double>{lost / 20000.0, runs ? double(lost) / runs : 0.0};
  };
  // Gilbert-Elliott: 1/6 of the time in the bad state, 4 commands per bad spell.
  const auto ge = mean_run(
      fault("channel.burst_loss", 0, 100, {{"p_good_to_bad", 0.05}, {"p_bad_to_good", 0.25}}));
  const auto bern = mean_run(fault("channel.loss", 0, 100, {{"probability", 1.0 / 6.0}}));
  EXPECT_NEAR(ge.first, 1.0 / 6.0, 0.02);
  EXPECT_NEAR(bern.first, 1.0 / 6.0, 0.02);
  EXPECT_NEAR(ge.second, 4.0, 0.5);
  EXPECT_NEAR(bern.second, 1.2, 0.1);
}

TEST(FaultInjection, DelayJitterReorderDuplicationAndFeedbackLatency) {
  EmulatorConfig cfg = config();
  cfg.watchdog_periods = 1000;
  EmulatorCore core(cfg);
  arm(core, {fault("channel.delay", 0.0, 0.1, {{"periods", 3}}),
             fault("channel.jitter", 0.2, 0.1, {{"max_periods", 4}}),
             fault("channel.reorder", 0.4, 0.1, {{"probability", 0.5}}),
             fault("channel.duplicate", 0.6, 0.1, {{"probability", 0.5}}),
             fault("channel.feedback_delay", 0.8, 0.1, {{"periods", 5}})});
  const auto fb = run(core, 1000);
  // Delay: the drives follow the command of 3 periods ago.
  EXPECT_EQ(fb[50].sequence, 51u - 3u);
  // Jitter: between 0 and 4 periods late, never going back.
  uint64_t prev = 0;
  int late = 0;
  for (size_t k = 200; k < 300; ++k) {
    EXPECT_GE(fb[k].sequence + 4, k + 1);
    EXPECT_GE(fb[k].sequence, prev);
    late += fb[k].sequence != k + 1 ? 1 : 0;
    prev = fb[k].sequence;
  }
  EXPECT_GT(late, 20);
  // Reordered and duplicated commands reach the drives, which ignore the older copies.
  EXPECT_GT(core.staleDeliveries(), 40u);
  // Feedback latency: the frame of 5 periods ago (sensor data and status alike).
  EXPECT_EQ(fb[850].drive_time_ns, (851 - 5) * kPeriodNs);
  EXPECT_EQ(fb[950].drive_time_ns, 951 * kPeriodNs) << "latency ends with the window";
}

TEST(FaultInjection, SameSeedSameFaultsBitForBitAnotherSeedOthers) {
  auto faulted = [](uint64_t seed) {
    EmulatorConfig cfg = config();
    cfg.watchdog_periods = 1000;
    EmulatorCore core(cfg);
    arm(core,
        {fault("channel.loss", 0.1, 0.3, {{"probability", 0.3}}),
         fault("channel.jitter", 0.2, 0.3, {{"max_periods", 3}}),
         fault("tracker.noise", 0.0, 1.0, {{"std_m", 1e-3}}),
         fault("encoder.missed_counts", 0.0, 1.0, {{"joint", 2}, {"fraction", 0.3}})},
        seed);
    return run(core, 800, 1.0);
  };
  const auto a = faulted(7), b = faulted(7), c = faulted(8);
  size_t differ = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(same(a[k], b[k])) << "period " << k;
    differ += same(a[k], c[k]) ? 0 : 1;
  }
  EXPECT_GT(differ, 100u);
}

TEST(FaultInjection, EncoderStuckJumpAndMissedCounts) {
  EmulatorConfig cfg = config();
  EmulatorCore clean(cfg), core(cfg);
  arm(core, {fault("encoder.stuck", 0.1, 0.1, {{"joint", 2}}),
             fault("encoder.jump", 0.3, 0, {{"joint", 3}, {"counts", 12345}}),
             fault("encoder.missed_counts", 0.0, 1.0, {{"joint", 1}, {"fraction", 0.25}})});
  const auto a = run(clean, 500, 1.5), b = run(core, 500, 1.5);
  // Stuck: joint 2 reports the same count through the window while it moves.
  EXPECT_EQ(b[150].encoder_counts[1], b[110].encoder_counts[1]);
  EXPECT_NE(a[150].encoder_counts[1], a[110].encoder_counts[1]);
  // ... and carries the missed motion as an offset afterwards.
  const int64_t offset = b[300].encoder_counts[1] - a[300].encoder_counts[1];
  EXPECT_EQ(b[450].encoder_counts[1] - a[450].encoder_counts[1], offset);
  // Jump: exactly `counts`, from the onset on.
  EXPECT_EQ(b[299].encoder_counts[2], a[299].encoder_counts[2]);
  EXPECT_EQ(b[300].encoder_counts[2] - a[300].encoder_counts[2], 12345);
  EXPECT_EQ(b[499].encoder_counts[2] - a[499].encoder_counts[2], 12345);
  // Missed counts: a quarter of joint 1's travel is never counted.
  const double travel = static_cast<double>(a[499].encoder_counts[0] - a[0].encoder_counts[0]);
  const double seen = static_cast<double>(b[499].encoder_counts[0] - b[0].encoder_counts[0]);
  ASSERT_GT(std::abs(travel), 1e4);
  EXPECT_NEAR(seen / travel, 0.75, 0.001);
}

TEST(FaultInjection, TrackerOcclusionStaleNoiseAndOffset) {
  EmulatorConfig cfg = config();
  EmulatorCore clean(cfg), core(cfg);
  arm(core, {fault("tracker.occlusion", 0.1, 0.05, {{"tracker", 1}}),
             fault("tracker.stale", 0.2, 0.05, {{"tracker", 2}}),
             fault("tracker.offset", 0.3, 0.05, {{"x_m", 0.01}, {"z_m", -0.002}}),
             fault("tracker.noise", 0.4, 0.1, {{"std_m", 2e-3}})});
  const auto a = run(clean, 600), b = run(core, 600);
  EXPECT_TRUE(a[120].sensors[0].valid);
  EXPECT_FALSE(b[120].sensors[0].valid);
  EXPECT_TRUE(b[160].sensors[0].valid) << "back after the window";
  // Stale: T2 repeats the sample it had at the onset (old time stamp, still valid).
  EXPECT_TRUE(b[240].sensors[1].valid);
  EXPECT_EQ(b[240].sensors[1].sample_time_ns, b[200].sensors[1].sample_time_ns);
  EXPECT_LT(b[240].sensors[1].sample_time_ns, a[240].sensors[1].sample_time_ns - 30 * kPeriodNs);
  // Offset: every tracker, exactly.
  EXPECT_NEAR(b[320].sensors[0].values[0] - a[320].sensors[0].values[0], 0.01, 1e-12);
  EXPECT_NEAR(b[320].sensors[3].values[2] - a[320].sensors[3].values[2], -0.002, 1e-12);
  // Noise: one draw per tracker sample, about the configured deviation.
  double sum2 = 0.0;
  int samples = 0;
  for (size_t k = 400; k < 500; k += 4) {
    for (size_t ax = 0; ax < 3; ++ax) {
      const double d = b[k].sensors[0].values[ax] - a[k].sensors[0].values[ax];
      sum2 += d * d;
      ++samples;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / samples), 2e-3, 0.6e-3);
}

TEST(FaultInjection, DriveFaultEstopOffsetAndStuckOutput) {
  EmulatorConfig cfg = config();
  cfg.watchdog_periods = 1000;
  EmulatorCore clean(cfg), core(cfg);
  arm(core, {fault("drive.fault", 0.05, 0.01, {{"joint", 3}}),
             fault("drive.voltage_offset", 0.0, 0.02, {{"joint", 1}, {"volts", 0.5}}),
             fault("drive.stuck_output", 0.0, 0.02, {{"joint", 2}})});
  std::vector<DriveFeedbackFrame> a, b;
  for (uint64_t k = 1; k <= 120; ++k) {
    const double v = 0.001 * static_cast<double>(k);
    clean.accept(command(k, v));
    a.push_back(clean.advance());
    core.accept(command(k, v));
    b.push_back(core.advance());
    if (k == 10) {
      // Offset: 0.5 V more on joint 1; stuck: joint 2 keeps the output of the onset.
      const auto& p = cfg.drives[0];
      EXPECT_NEAR(core.state().motor_torque[0] - clean.state().motor_torque[0],
                  0.5 / p.voltage_limit * p.rated_torque, 0.02 * p.rated_torque);
      EXPECT_LT(std::abs(core.state().motor_torque[1]), std::abs(clean.state().motor_torque[1]));
    }
  }
  // Drive fault: joint 3 alone loses torque and brakes, latched after the window.
  EXPECT_EQ(b[48].status[2] & status_bit::kFault, 0u);
  EXPECT_NE(b[50].status[2] & status_bit::kFault, 0u);
  EXPECT_NE(b[110].status[2] & status_bit::kBrake, 0u);
  EXPECT_EQ(b[110].status[1] & status_bit::kBrake, 0u);
  EXPECT_EQ(b[110].fault_word, fault_bit::kDriveFault);
  DriveCommandFrame reset = command(121, 0.0);
  reset.fault_reset = true;
  core.accept(reset);
  EXPECT_EQ(core.advance().fault_word, 0u);

  // E-stop: everything off and braked, latched; a reset while pressed does not clear it.
  EmulatorCore stop(cfg);
  arm(stop, {fault("drive.estop", 0.02, 0.03)});
  auto s = run(stop, 40);
  for (size_t j = 0; j < 5; ++j) EXPECT_NE(s[30].status[j] & status_bit::kEstop, 0u);
  EXPECT_NE(s[30].status[0] & status_bit::kBrake, 0u);
  reset.sequence = 41;
  stop.accept(reset);
  EXPECT_EQ(stop.advance().fault_word, fault_bit::kEstop) << "still pressed";
  s = run(stop, 20, 0.0, 42);
  EXPECT_EQ(s.back().fault_word, fault_bit::kEstop) << "released, not reset";
  reset.sequence = 62;
  stop.accept(reset);
  EXPECT_EQ(stop.advance().fault_word, 0u);
}

TEST(FaultInjection, PayloadDropAndRestart) {
  EmulatorCore core(config());
  WireError payload_error;
  ASSERT_TRUE(core.setPayload(2.2, payload_error)) << payload_error.message;
  FaultSpecText restart = fault("emulator.restart", 0, 0);
  restart.at_sequence = 30;
  arm(core, {fault("plant.payload_drop", 0.01, 0), restart});
  run(core, 20);
  EXPECT_EQ(core.payload(), 0.0);
  EXPECT_FALSE(core.takeRestart());
  run(core, 10, 0.0, 21);
  EXPECT_TRUE(core.takeRestart()) << "at the arrival of command 30";
  EXPECT_FALSE(core.takeRestart());
  EXPECT_FALSE(core.drivesEnabled());
  EXPECT_EQ(core.counters().restarts, 1u);
  // A reset re-arms the schedule: the same faults again.
  core.reset({});
  ASSERT_TRUE(core.setPayload(2.2, payload_error)) << payload_error.message;
  run(core, 20);
  EXPECT_EQ(core.payload(), 0.0);
}

}  // namespace
}  // namespace hil::emu
