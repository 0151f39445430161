// The cyclic path allocates nothing: command decode and validation, one emulator
// period (drives, Bullet plant, sensors, truth history), feedback encode, and the
// controller's decode, DOB, DPF, law update and command encode; nor does the numeric IK
// the tracker-fed laws call in the cycle. operator new is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

// dh_kinematics.h still defines an IkStatus of its own in hil::ctl (PaperIk is not an
// InverseKinematics yet); it is renamed in this file so that numeric_ik.h fits beside it.
// Drop the two macro lines when PaperIk returns the interface's enum.
#define IkStatus PaperIkStatus
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/control/disturbance_observer.h"
#include "hil/ctl/control/dual_position_feedback.h"
#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/ctl/model/rigid_body_model.h"
#include "hil/ctl/sensing/tracker_joint_sensor.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/wire/drive_codec.h"
#undef IkStatus

#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/robot/robot_description.h"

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

extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) noexcept {
  if (g_counting_malloc.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}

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

TEST(NoAllocation, CyclicPathOfEmulatorAndControllerAllocatesNothing) {
  const std::string src = HIL_SOURCE_DIR;
  emu::EmulatorCore core(emu::loadEmulatorConfig(src + "/configs/emulator/dobdpf.yaml"));
  core.setPayload(2.2);
  core.reset({});
  // With the faults that leave the drives on active in the counted cycles: their draws
  // and delivery queues are fixed-size too.
  {
    std::vector<FaultSpecText> f;
    for (const char* kind :
         {"channel.jitter", "channel.reorder", "channel.duplicate", "channel.feedback_delay",
          "tracker.noise", "tracker.offset", "tracker.stale", "encoder.missed_counts",
          "drive.voltage_offset", "drive.stuck_output", "encoder.jump"}) {
      FaultSpecText s;
      s.kind = kind;
      s.at_time_ns = 60'000'000;
      s.duration_s = 0.02;
      s.period_s = 0.1;
      f.push_back(s);
    }
    WireError e;
    ASSERT_TRUE(core.setFaultSchedule({3, f}, e)) << e.message;
  }
  const ctl::ControllerConfig cfg =
      ctl::loadControllerConfig(src + "/configs/controller/dobdpf_conventional.yaml");
  const ctl::RigidBodyModel model(cfg.robot);
  ctl::SemiClosedLoop law(model, cfg.gains, {100, 100, 100, 100, 100}, cfg.loop, 1e-3);
  ctl::DisturbanceObserver dob(model, {2.0, 2.0, 0.6, 0.05, 0.05}, 20.0, 1e-3);
  ctl::DualPositionFeedback dpf(5, 0.05, 1e-3), tracker_dpf(5, 0.05, 1e-3);
  const ctl::DhKinematics kin(cfg.dh, cfg.tool);
  const ctl::PaperIk ik(kin);
  ctl::TrackerJointSensor tracker(loadTrackerCalibration(src + "/configs/calibration/tracker.yaml"),
                                  Eigen::Vector3d(0.0, 0.05, 0.0), ik, 5);
  int tracker_samples = 0;
  ctl::JointVector torque = ctl::JointVector::Zero(5);
  DriveCodec emulator_codec, controller_codec;
  ctl::JointVector q_ref(5), qd(5), qdd(5);
  for (int i = 0; i < 5; ++i) q_ref(i) = core.config().home[static_cast<size_t>(i)];
  qd.setZero();
  qdd.setZero();
  DriveCommandFrame cmd, decoded;
  cmd.joint_count = 5;
  cmd.enable = true;
  DriveFeedbackFrame fb;
  HandshakeInfo hs;
  HelloInfo hello;
  WireError err;

  auto cycle = [&](uint64_t k) {
    // controller: decode feedback, update, encode the command
    const auto fb_bytes = emulator_codec.encodeFeedback(core.feedback());
    if (controller_codec.decodeEmulatorMessage(fb_bytes.data(), fb_bytes.size(), fb, hs, err) !=
        EmulatorMessageKind::kFeedback)
      return false;
    ctl::JointVector q_m(5);
    for (int i = 0; i < 5; ++i) {
      q_m(i) = static_cast<double>(fb.encoder_counts[static_cast<size_t>(i)]) / 1048576.0 * 2 *
               M_PI / 100.0;
    }
    const ctl::JointVector& gap = dpf.update(dob.update(torque, q_m) / 4900.0);
    // The tracker-fed laws' sensor and filter, on the emulator's own T1 samples.
    if (tracker.update(fb.emulator_time_ns, fb.tracker, q_m) == ctl::TrackerGapStatus::kNewSample)
      ++tracker_samples;
    (void)tracker_dpf.update(tracker.gap());
    const ctl::JointVector& tau = law.update({&q_ref, &qd, &qdd}, q_m, &gap);
    torque = tau;
    for (int i = 0; i < 5; ++i)
      cmd.voltage[static_cast<size_t>(i)] = std::clamp(tau(i) / 239.0 * 10.0, -10.0, 10.0);
    cmd.sequence = k;
    const auto cmd_bytes = controller_codec.encodeCommand(cmd);
    // emulator: decode, validate, latch, one period
    if (emulator_codec.decodeControllerMessage(cmd_bytes.data(), cmd_bytes.size(), decoded, hello,
                                               err) != ControllerMessageKind::kCommand)
      return false;
    if (!core.validate(decoded, err)) return false;
    core.latch(decoded);
    core.advance();
    return true;
  };
  for (uint64_t k = 1; k <= 50; ++k) ASSERT_TRUE(cycle(k));  // warm-up: first-use buffers
  g_allocations = 0;
  g_counting = true;
  bool ok = true;
  for (uint64_t k = 51; k <= 2050; ++k) ok = ok && cycle(k);
  g_counting = false;
  ASSERT_TRUE(ok);
  EXPECT_EQ(g_allocations.load(), 0) << "allocations in 2000 cycles";
  EXPECT_GT(tracker_samples, 400);  // 250 Hz: the IK path ran
  EXPECT_TRUE(core.drivesEnabled());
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
