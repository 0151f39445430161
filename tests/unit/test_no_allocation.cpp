// The cyclic path allocates nothing: hil-controller's cycle (feedback decode, supervisor,
// law, command encode, log) and the emulator's period (command decode and validation,
// drive channel, drives, Bullet plant, sensors, sensor faults, feedback encode) for every
// law. operator new and malloc are counted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>

#include "controller_on_core.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/drive/joint_angles.h"
#include "hil/ctl/drive/shm_drive_link.h"
#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/ctl/model/rigid_body_model.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/robot/robot_description.h"
#include "hil/wire/drive_codec.h"
#include "shm_pair.h"

// The replaced operators pair malloc with free; GCC cannot see that they replace the
// global ones and warns about the pairing.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
// Eigen takes its heap from malloc, not operator new: counted apart, for the tests that
// ask (the IK's fixed-size Eigen types must really stay off the heap).
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting_malloc{false};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns malloc (a replacement would hand its free foreign blocks); it
// calls a hook on every allocation instead (sanitizer/allocator_interface.h, which GCC's
// packages do not ship).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void countMalloc(const volatile void*, std::size_t) {
  if (g_counting_malloc.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
}
void ignoreFree(const volatile void*) {}
// Both hooks are needed: with a null one the call installs nothing (and returns 0).
const int g_hook_installed = __sanitizer_install_malloc_and_free_hooks(countMalloc, ignoreFree);
}  // namespace
#else
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) noexcept {
  if (g_counting_malloc.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
#endif

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p =
          std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) &
                                                              ~(static_cast<std::size_t>(a) - 1)))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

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
  core.setPayload(2.2);
  core.reset({});
  armFaults(core);
  // The log streamed as hil-controller --log streams it: rows formatted in the cycle,
  // written once per emulated second (2000 cycles: at least two writes at 1 ms).
  const std::string csv = "/tmp/hil-test-" + std::to_string(getpid()) + "-no-allocation.csv";
  test::ControllerOnCore run(core, src + controller_config, 2050, csv);
  for (size_t k = 0; k < 50; ++k) run.runCycle();  // warm-up
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  g_counting_malloc = true;
  for (size_t k = 50; k < 2050; ++k) run.runCycle();
  g_counting = false;
  g_counting_malloc = false;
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

TEST(NoAllocation, TheDffPapersLawsOnTheRv2ajAllocateNothing) {
  for (const char* law : {"ctc", "dff"}) {
    expectCyclesAllocateNothing("/configs/emulator/rv2aj.yaml",
                                std::string("/configs/controller/rv2aj_") + law + ".yaml");
  }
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
  ctl::ShmDriveLink link(ep);
  const HandshakeInfo hs = link.connect("no-allocation", 2000ms);
  DriveFeedbackFrame fb;
  WireError err;
  ASSERT_EQ(link.receive(fb, err, 2000ms), ctl::ReceiveStatus::kFeedback);
  s.halt();
  DriveCommandFrame cmd;
  cmd.joint_count = static_cast<int>(hs.joints.size());
  cmd.interface = hs.command_interface;
  auto cycle = [&](uint64_t k) {
    cmd.sequence = k;
    if (!link.send(cmd) || s.server.drain(false) != 1) return false;
    return link.receive(fb, err, 0ms) == ctl::ReceiveStatus::kFeedback;
  };
  for (uint64_t k = 1; k <= 50; ++k) ASSERT_TRUE(cycle(k)) << err.message;
  const uint64_t before = fb.sequence;
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  g_counting_malloc = true;
  bool all = true;
  for (uint64_t k = 51; k <= 2050; ++k) all = cycle(k) && all;
  for (int k = 0; k < 1000; ++k) s.server.publishFeedback();  // nobody reads these
  g_counting = false;
  g_counting_malloc = false;
  EXPECT_TRUE(all) << err.message;
  EXPECT_EQ(fb.sequence, before + 2000);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new on the shm drive path";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc on the shm drive path";
  EXPECT_EQ(s.server.droppedReplies(), 0u);
  ASSERT_EQ(link.receive(fb, err, 0ms), ctl::ReceiveStatus::kFeedback);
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
  const ctl::RigidBodyModel arm(loadRobotDescription(src + "/configs/robots/dobdpf_5dof.urdf"));
  const ctl::RigidBodyModel planar(loadRobotDescription(src + "/configs/robots/planar_2link.urdf"));
  const ctl::NumericIk ik(arm, ctl::IkTask::kPositionAndDirection);
  const ctl::NumericIk ik_planar(planar, ctl::IkTask::kPosition);
  const auto emu_cfg = emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml");
  ctl::JointVector home(5), q(5), q2(2), stretched(2);
  for (int i = 0; i < 5; ++i) home(i) = emu_cfg.home[static_cast<size_t>(i)];
  stretched << std::atan2(0.1, 0.3), 0.0;
  int solved = 0, refused = 0;
  auto count = [&](ctl::IkStatus s) { s == ctl::IkStatus::kOk ? ++solved : ++refused; };
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  g_counting_malloc = true;
  // The paper's circle as the cycle tracks it, then a cold start, an unreachable target,
  // and on the 2-link arm a target behind its elbow limit and one from a singular seed.
  ctl::JointVector seed = home;
  for (int k = 0; k <= 1000; ++k) {
    const double a = 2 * M_PI * k / 1000.0;
    count(ik.solve({Eigen::Vector3d(0.4 + 0.1 * std::cos(a), 0.1 * std::sin(a), 0.2)}, seed, q));
    seed = q;
  }
  count(ik.solve({Eigen::Vector3d(0.3, 0.0, 0.2)}, home, q));
  count(ik.solve({Eigen::Vector3d(1.5, 0.0, 0.2)}, home, q));
  count(ik_planar.solve({Eigen::Vector3d(0.03, 0.0, 0.0)}, stretched, q2));
  count(ik_planar.solve({Eigen::Vector3d(0.3, 0.0, 0.1)}, stretched, q2));
  g_counting = false;
  g_counting_malloc = false;
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in 1005 solves";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in 1005 solves";
  EXPECT_EQ(solved, 1003);  // the paths above ran: the circle, the cold start, the escape
  EXPECT_EQ(refused, 2);
}

}  // namespace
}  // namespace hil
