// The cyclic path allocates nothing: hil-controller's cycle (feedback decode, supervisor,
// law, command encode, log) and the emulator's period (command decode and validation,
// drive channel, drives, Bullet plant, sensors, sensor faults, feedback encode) for every
// law. operator new and malloc are counted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>

#include "allocation_counter.h"
#include "controller_on_core.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/ctl/trajectory/reference_stream.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/emu/server/recorder.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/model/rigid_body_model.h"
#include "hil/robot/robot_description.h"
#include "hil/sdk/shm_drive_link.h"
#include "hil/wire/drive_codec.h"
#include "hil_arm/model.h"
#include "scratch.h"
#include "shm_pair.h"

namespace hil {
namespace {

TEST(NoAllocation, TheCounterCountsAnAllocation) {
  g_allocations = 0;
  g_counting = true;
  auto* p = new std::vector<int>(100);
  g_counting = false;
  delete p;
  EXPECT_GE(g_allocations.load(), 1);
}

// A scenario's emulator core with the faults that leave the drives on active in the
// counted cycles: their draws and delivery queues are fixed-size too.
void armFaults(emu::EmulatorCore& core) {
  auto has = [&](const std::string& kind) {
    for (const SensorInfo& s : core.handshake().sensors) {
      if (s.kind == kind) return true;
    }
    return false;
  };
  std::vector<FaultSpecText> f;
  for (const std::string kind :
       {"channel.jitter", "channel.reorder", "channel.duplicate", "channel.feedback_delay",
        "tracker.noise", "tracker.offset", "tracker.stale", "encoder.missed_counts",
        "drive.voltage_offset", "drive.stuck_output", "encoder.jump", "accel.bias", "accel.drift",
        "accel.stuck"}) {
    FaultSpecText s;
    s.kind = kind;
    s.at_time_ns = 60'000'000;
    s.duration_s = 0.02;
    s.period_s = 0.1;
    if (kind.rfind("tracker.", 0) == 0 && !has("tracker")) continue;
    if (kind.rfind("accel.", 0) == 0 && !has("accelerometer")) continue;
    f.push_back(s);
  }
  WireError e;
  ASSERT_TRUE(core.setFaultSchedule({3, f}, e)) << e.message;
}

// The real cycle of hil-controller (drive link, law, supervisor, log) against the real
// emulator core through both codecs: no allocation in 2000 cycles after a warm-up.
void expectCyclesAllocateNothing(const std::string& emulator_config,
                                 const std::string& controller_config) {
  const std::string src = HIL_SOURCE_DIR;
  emu::EmulatorCore core(emu::loadEmulatorConfig(src + emulator_config));
  WireError payload_error;
  ASSERT_TRUE(core.setPayload(2.2, payload_error)) << payload_error.message;
  core.reset({});
  armFaults(core);
  // The log streamed as hil-controller --log streams it: rows formatted in the cycle,
  // written once per emulated second (2000 cycles: at least two writes at 1 ms).
  const std::string csv = hil::test::scratchPath("no-allocation.csv");
  test::ControllerOnCore run(core, src + controller_config, 2050, csv);
  for (size_t k = 0; k < 50; ++k) run.runCycle();  // warm-up
  startCounting();
  for (size_t k = 50; k < 2050; ++k) run.runCycle();
  stopCounting();
  EXPECT_EQ(g_allocations.load(), 0) << controller_config << ": operator new in 2000 cycles";
  EXPECT_EQ(g_mallocs.load(), 0) << controller_config << ": malloc in 2000 cycles";
  EXPECT_TRUE(core.drivesEnabled());
  EXPECT_EQ(run.log().size(), 2050u);
  run.log().finish();
  std::ifstream in(csv);
  size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 2051u) << csv << ": a header and a row per cycle";
  std::remove(csv.c_str());
}

// The drive SDK's loop as a user writes it (examples/cpp/joint_pd): Robot::control with
// a callback that asks hil_arm::Model for gravity, over the emulator core through both
// codecs: no allocation once warm (the callback's counter says when warm).
TEST(NoAllocation, TheSdksControlLoopWithAModelInTheCallbackAllocatesNothing) {
  const std::string src = HIL_SOURCE_DIR;
  emu::EmulatorCore core(emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml"));
  core.reset({});
  const hil_arm::Model model(src + "/configs/robots/dobdpf_5dof.urdf");
  hil_arm::Robot robot = sdk::connectRobot(std::make_unique<test::CoreDriveLink>(core), "sdk",
                                           std::chrono::milliseconds(1000));
  const hil_arm::JointVector goal = robot.read().q;
  const uint64_t cycles = robot.control([&](const hil_arm::RobotState& s, double) {
    if (s.cycle == 50) startCounting();
    hil_arm::Torques t(200.0 * (goal - s.q) + model.gravity(s.q));
    if (s.cycle + 1 < 2050) return t;
    stopCounting();
    return t.finish();
  });
  EXPECT_EQ(cycles, 2050u);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 2000 cycles of Robot::control";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 2000 cycles of Robot::control";
}

// A log in parts (--max-size, --rotate): a new part every 100 kB, opened, named and the
// oldest removed in the cycle, allocates nothing either.
TEST(NoAllocation, ALogInRotatedPartsAllocatesNothing) {
  const std::string src = HIL_SOURCE_DIR;
  emu::EmulatorCore core(emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml"));
  core.reset({});
  const std::string csv = hil::test::scratchPath("parts.csv");
  test::ControllerOnCore run(core, src + "/configs/controller/dobdpf_conventional.yaml", 2050, csv,
                             {100'000, 2});
  for (size_t k = 0; k < 50; ++k) run.runCycle();
  startCounting();
  for (size_t k = 50; k < 2050; ++k) run.runCycle();
  stopCounting();
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 2000 cycles";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 2000 cycles";
  run.log().finish();
  size_t parts = 0;
  for (int i = 1; i < 1000; ++i) {
    const std::string p = csv + "." + std::to_string(i);
    if (std::ifstream(p).good()) ++parts, std::remove(p.c_str());
  }
  EXPECT_EQ(parts, 2u) << "the newest two of more than 5 parts";
  EXPECT_FALSE(std::ifstream(csv).good());
}

TEST(NoAllocation, TheDffPapersLawsOnTheRv2ajAllocateNothing) {
  for (const char* law : {"ctc", "dff", "ctc_compute_delay", "dff_mass_matrix"}) {
    expectCyclesAllocateNothing("/configs/emulator/rv2aj.yaml",
                                std::string("/configs/controller/rv2aj_") + law + ".yaml");
  }
  expectCyclesAllocateNothing("/configs/emulator/rv2aj_cad.yaml",
                              "/configs/controller/rv2aj_cad_ctc.yaml");
}

TEST(NoAllocation, TheAbdobPapersLawsOnTheRigidArmAllocateNothing) {
  for (const char* law : {"cartesian_pd", "abdob"}) {
    expectCyclesAllocateNothing("/configs/emulator/planar_2link.yaml",
                                std::string("/configs/controller/planar_2link_") + law + ".yaml");
  }
}

TEST(NoAllocation, ThePdCycleOnTheRigidArmWithItsAccelerometerAllocatesNothing) {
  expectCyclesAllocateNothing("/configs/emulator/planar_2link.yaml",
                              "/configs/controller/planar_2link_pd.yaml");
}

TEST(NoAllocation, EveryLawsCycleOnTheElasticArmAllocatesNothing) {
  for (const char* law : {"conventional", "dob_dpf", "tracker_dpf", "fully_closed"}) {
    expectCyclesAllocateNothing("/configs/emulator/dobdpf.yaml",
                                std::string("/configs/controller/dobdpf_") + law + ".yaml");
  }
}

// The co-located transport's cycle, both ends (ShmDriveLink and ShmDriveTransport under
// the DriveServer): connected on the server's thread, then driven from this one, so that
// every call is counted. Then a controller that stops reading: the server overwrites its
// ring, allocates nothing, and the reader sees the gap.
TEST(NoAllocation, TheShmDrivePathAllocatesNothingEitherWay) {
  using namespace std::chrono_literals;
  const std::string ep = test::uniqueShmEndpoint("no-allocation");
  test::ShmServer s(ep);
  s.start();
  sdk::ShmDriveLink link(ep);
  const HandshakeInfo hs = link.connect("no-allocation", 2000ms);
  DriveFeedbackFrame fb;
  WireError err;
  ASSERT_EQ(link.receive(fb, err, 2000ms), sdk::ReceiveStatus::kFeedback);
  s.halt();
  DriveCommandFrame cmd;
  cmd.joint_count = static_cast<int>(hs.joints.size());
  cmd.interface = hs.command_interface;
  auto cycle = [&](uint64_t k) {
    cmd.sequence = k;
    if (!link.send(cmd) || s.server.drain(false) != 1) return false;
    return link.receive(fb, err, 0ms) == sdk::ReceiveStatus::kFeedback;
  };
  for (uint64_t k = 1; k <= 50; ++k) ASSERT_TRUE(cycle(k)) << err.message;
  const uint64_t before = fb.sequence;
  startCounting();
  bool all = true;
  for (uint64_t k = 51; k <= 2050; ++k) all = cycle(k) && all;
  for (int k = 0; k < 1000; ++k) s.server.publishFeedback();  // nobody reads these
  stopCounting();
  EXPECT_TRUE(all) << err.message;
  EXPECT_EQ(fb.sequence, before + 2000);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new on the shm drive path";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc on the shm drive path";
  EXPECT_EQ(s.server.droppedReplies(), 0u);
  ASSERT_EQ(link.receive(fb, err, 0ms), sdk::ReceiveStatus::kFeedback);
  EXPECT_GE(link.skippedFeedback(), 1000u - drive::kShmRingSlots);
  EXPECT_TRUE(s.server.connected());  // a controller that does not read keeps its lease
}

TEST(NoAllocation, TheMallocCounterSeesEigensHeap) {
  g_mallocs = 0;
  g_counting_malloc = true;
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(20, 20);
  g_counting_malloc = false;
  EXPECT_GT(m.squaredNorm(), 0.0);
  EXPECT_GE(g_mallocs.load(), 1);
}

TEST(NoAllocation, NumericIkSolvesWithoutAllocatingOnBothArms) {
  const std::string src = HIL_SOURCE_DIR;
  const RigidBodyModel arm(loadRobotDescription(src + "/configs/robots/dobdpf_5dof.urdf"));
  const RigidBodyModel planar(loadRobotDescription(src + "/configs/robots/planar_2link.urdf"));
  const ctl::NumericIk ik(arm, ctl::IkTask::kPositionAndDirection);
  const ctl::NumericIk ik_planar(planar, ctl::IkTask::kPosition);
  const auto emu_cfg = emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml");
  JointVector home(5), q(5), q2(2), stretched(2);
  for (int i = 0; i < 5; ++i) home(i) = emu_cfg.plant.home[static_cast<size_t>(i)];
  stretched << std::atan2(0.1, 0.3), 0.0;
  int solved = 0, refused = 0;
  auto count = [&](ctl::IkStatus s) { s == ctl::IkStatus::kOk ? ++solved : ++refused; };
  startCounting();
  // The paper's circle as the cycle tracks it, then a cold start, an unreachable target,
  // and on the 2-link arm a target behind its elbow limit and one from a singular seed.
  JointVector seed = home;
  for (int k = 0; k <= 1000; ++k) {
    const double a = 2 * M_PI * k / 1000.0;
    count(ik.solve({Eigen::Vector3d(0.4 + 0.1 * std::cos(a), 0.1 * std::sin(a), 0.2)}, seed, q));
    seed = q;
  }
  count(ik.solve({Eigen::Vector3d(0.3, 0.0, 0.2)}, home, q));
  count(ik.solve({Eigen::Vector3d(1.5, 0.0, 0.2)}, home, q));
  count(ik_planar.solve({Eigen::Vector3d(0.03, 0.0, 0.0)}, stretched, q2));
  count(ik_planar.solve({Eigen::Vector3d(0.3, 0.0, 0.1)}, stretched, q2));
  stopCounting();
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 1005 solves";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 1005 solves";
  EXPECT_EQ(solved, 1003);  // the paths above ran: the circle, the cold start, the escape
  EXPECT_EQ(refused, 2);
}

// A recording of any length: every period's entry is copied into the recorder's fixed
// buffer, which is written out when full (1.4 MB here: five write-outs).
TEST(NoAllocation, RecordingPeriodsAllocatesNothing) {
  emu::Recorder r;
  const std::string path = hil::test::scratchPath("alloc.hilrec");
  r.open(path, [](uint32_t) { return std::vector<std::string>{std::string(100, 'h')}; });
  const std::vector<uint8_t> entry(700, 0x12);
  startCounting();
  bool ok = true;
  for (int k = 0; k < 2000; ++k) ok = r.write(entry) && ok;
  r.flushIfDue();
  stopCounting();
  EXPECT_TRUE(ok);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 2000 entries";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 2000 entries";
  r.close();
  EXPECT_GT(std::filesystem::file_size(path), 2000u * 700u);
  std::filesystem::remove(path);
}

// The snapshot a recording part starts with is taken in the cycle that begins the part,
// into a buffer reserved beforehand for its largest size (every queue full).
TEST(NoAllocation, ASnapshotIntoItsReservedBufferAllocatesNothing) {
  const std::string src = HIL_SOURCE_DIR;
  emu::EmulatorCore core(emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml"));
  WireError payload_error;
  ASSERT_TRUE(core.setPayload(2.2, payload_error)) << payload_error.message;
  core.reset({});
  armFaults(core);
  test::ControllerOnCore run(core, src + "/configs/controller/dobdpf_conventional.yaml", 1050);
  for (size_t k = 0; k < 50; ++k) run.runCycle();
  std::vector<uint8_t> buffer;
  buffer.reserve(core.snapshotCapacity());
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  g_counting_malloc = true;
  size_t bytes = 0;
  for (size_t k = 50; k < 1050; ++k) {
    run.runCycle();
    core.snapshotInto(buffer);
    bytes = std::max(bytes, buffer.size());
  }
  g_counting = false;
  g_counting_malloc = false;
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 1000 snapshots";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 1000 snapshots";
  EXPECT_GT(bytes, 1000u);
  WireError e;
  EXPECT_TRUE(core.restore(buffer, e)) << e.message;  // a whole snapshot
}

}  // namespace
}  // namespace hil

namespace hil {
namespace {

struct Heap {
  long allocations, bytes, mallocs;
};

template <typename F>
Heap heapOf(F&& f) {
  startCounting();
  f();
  stopCounting();
  return {g_allocations.load(), g_bytes.load(), g_mallocs.load()};
}

class StreamedPlanHeap : public ::testing::Test {
 protected:
  const std::string src = HIL_SOURCE_DIR;
  const RigidBodyModel arm{loadRobotDescription(src + "/configs/robots/dobdpf_5dof.urdf")};
  const ctl::NumericIk ik{arm, ctl::IkTask::kPositionAndDirection};
  JointVector home = [this] {
    const auto cfg = emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml");
    JointVector q(5);
    for (int i = 0; i < 5; ++i) q(i) = cfg.plant.home[static_cast<size_t>(i)];
    return q;
  }();
  // A dwell of `seconds`, then `times` out-and-back strokes of 0.4 s.
  static ctl::PathProgram holdThenStrokes(double seconds, uint64_t times) {
    ctl::PathProgram p;
    ctl::Segment d, c;
    d.duration_s = seconds;
    c.type = ctl::Segment::Type::kCosine;
    c.stroke = {0.0, 0.01, 0.02};
    c.period_s = 0.4;
    p.segments = {d, c, d};
    p.segments[2].duration_s = 0.05;
    p.repeats.push_back({1, 2, times});
    return p;
  }
};

// The check keeps nothing per sample: a day's hold and a million strokes take the heap
// that a second's hold and two strokes take, allocation for allocation.
TEST_F(StreamedPlanHeap, PlanningADayAndAMillionPeriodsTakesTheHeapOfASecondAndTwo) {
  ctl::Plan short_plan, long_plan;
  const Heap a =
      heapOf([&] { short_plan = ctl::planProgram(holdThenStrokes(1.0, 2), ik, home, 100, 1e-3); });
  const Heap b = heapOf([&] {
    long_plan = ctl::planProgram(holdThenStrokes(86400.0, 1'000'000), ik, home, 100, 1e-3);
  });
  EXPECT_EQ(a.allocations, b.allocations);
  EXPECT_EQ(a.bytes, b.bytes);
  EXPECT_LT(b.bytes, 64 * 1024) << "the plan's copy of the program, its windows, the messages";
  EXPECT_GT(long_plan.cycles, 86'400'000u + 1'000'000u * 450u - 1u);
  EXPECT_EQ(short_plan.checked_poses, long_plan.checked_poses);
}

// The stream's next() allocates nothing, whatever it produces: the circle experiment's
// move and circle with the numeric IK, and 40 repetitions of a stroke (enough to pass
// through the repeat block many times; 300 took four minutes in the Debug + ASan run).
TEST_F(StreamedPlanHeap, StreamingSamplesAllocatesNothingOverManyPeriods) {
  const ctl::Plan circle = ctl::planProgram(
      ctl::loadProgram(src + "/configs/experiments/circle.yaml"), ik, home, 100, 1e-3);
  const ctl::Plan strokes = ctl::planProgram(holdThenStrokes(0.5, 40), ik, home, 100, 1e-3);
  for (const ctl::Plan* plan : {&circle, &strokes}) {
    ctl::ReferenceStream stream(*plan);
    ctl::ReferenceSample r;
    size_t n = 0;
    const Heap h = heapOf([&] {
      while (stream.next(r)) ++n;
    });
    EXPECT_EQ(n, plan->cycles);
    EXPECT_EQ(h.allocations, 0) << "operator new in " << n << " samples";
    EXPECT_EQ(h.mallocs, 0) << "malloc in " << n << " samples";
  }
  EXPECT_GT(strokes.cycles, 40u * 450u);
}

}  // namespace
}  // namespace hil
