// The streamed planner: its samples equal to the bit those of the planner that kept them
// all (hashes recorded from main's planner before the change), a 24 h dwell checked with
// bounded work, repeat: blocks.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "dobdpf_kinematics.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/ctl/trajectory/reference_stream.h"
#include "hil/util/config_error.h"
#include "plan_samples.h"
#include "scratch.h"

namespace hil::ctl {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

// FNV-1a over the bytes of every field of every sample.
class Fnv {
 public:
  void add(const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 1099511628211ull;
  }
  void add(const JointVector& v) { add(v.data(), sizeof(double) * static_cast<size_t>(v.size())); }
  void add(const Eigen::Vector3d& v) { add(v.data(), sizeof(double) * 3); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 1469598103934665603ull;
};

uint64_t hashOf(const std::vector<ReferenceSample>& samples) {
  Fnv f;
  for (const ReferenceSample& s : samples) {
    f.add(s.q), f.add(s.qd), f.add(s.qdd), f.add(s.cartesian), f.add(s.cartesian_velocity);
    f.add(&s.segment, sizeof s.segment);
  }
  return f.value();
}

class StreamedPlan : public ::testing::Test {
 protected:
  test::DobDpfKinematics arm;
  RigidBodyModel model{arm.cfg.robot};
  NumericIk numeric{model, IkTask::kPositionAndDirection};
  const JointVector start = [this] {
    JointVector q;
    EXPECT_EQ(arm.ik.solve({0.3, 0.0, 0.1}, {0, 0, -1}, q), IkStatus::kOk);
    return q;
  }();
  uint64_t hashOfProgram(const PathProgram& p, const InverseKinematics& ik, int m) {
    const std::vector<ReferenceSample> s = test::samplesOf(planProgram(p, ik, start, m, 1e-3));
    return hashOf(s);
  }
};

PathProgram dithered() {
  PathProgram p;
  Segment d;
  d.duration_s = 2.0;
  d.dither_rad = {0.01, 0.02, 0.0, 0.01, 0.0, 0.0};
  d.dither_hz = 2.0;
  p.segments = {d};
  return p;
}

PathProgram strokes() {
  PathProgram p;
  Segment c, q, d;
  c.type = Segment::Type::kCosine;
  c.stroke = {0.0, 0.0, 0.02};
  c.period_s = 2.0;
  c.cycles = 1.5;
  q.type = Segment::Type::kQuintic;
  q.to = {0.35, 0.05, 0.15};
  q.duration_s = 1.0;
  d.duration_s = 0.4;
  p.segments = {c, d, q, d};
  return p;
}

TEST_F(StreamedPlan, SamplesEqualThoseOfThePlannerThatKeptThemAll) {
  const PathProgram circle = loadProgram(kSrc + "/configs/experiments/circle.yaml");
  const PathProgram calibrate = loadProgram(kSrc + "/configs/experiments/calibrate.yaml");
  EXPECT_EQ(hashOfProgram(circle, arm.ik, 100), 0x45da837c2990f7fdull);
  EXPECT_EQ(hashOfProgram(circle, numeric, 100), 0x542537e11d6933bcull);
  EXPECT_EQ(hashOfProgram(calibrate, numeric, 50), 0x47706bd7216d009cull);
  EXPECT_EQ(hashOfProgram(dithered(), arm.ik, 10), 0x74d9011eda68bd01ull);
  EXPECT_EQ(hashOfProgram(strokes(), numeric, 30), 0xa764a9cb2ea79b8aull);
}

constexpr int64_t kDay = 86400;

PathProgram dwellOf(double seconds) {
  PathProgram p;
  p.segments.resize(1);
  p.segments[0].duration_s = seconds;
  return p;
}

// A day of holding at 1 kHz is 86.4 million samples; the check solves a handful.
TEST_F(StreamedPlan, ADayLongDwellIsCheckedWithAFewPosesWhateverItsLength) {
  const int m = 100;
  const Plan day = planProgram(dwellOf(kDay), arm.ik, start, m, 1e-3);
  EXPECT_EQ(day.cycles, static_cast<size_t>(kDay) * 1000 + m + 1);
  const Plan second = planProgram(dwellOf(1.0), arm.ik, start, m, 1e-3);
  EXPECT_EQ(day.checked_poses, second.checked_poses);
  EXPECT_LE(day.checked_poses, static_cast<size_t>(m) + 2);
  // A move before the day: the dwell settles after a few solves of the numeric IK.
  PathProgram moved = dwellOf(kDay);
  Segment line;
  line.type = Segment::Type::kLinear;
  line.to = {0.32, 0.02, 0.12};
  moved.segments.insert(moved.segments.begin(), line);
  const Plan busy = planProgram(moved, numeric, start, m, 1e-3);
  EXPECT_GT(busy.cycles, static_cast<size_t>(kDay) * 1000);
  EXPECT_LT(busy.checked_poses, 5000u) << "the line is about 800 poses";
}

// The streamed day holds its pose at every sample we look at, to the end.
TEST_F(StreamedPlan, AStreamedHoldEndsWhereItBeganAtTheCountThePlanSaid) {
  const Plan plan = planProgram(dwellOf(600.0), arm.ik, start, 10, 1e-3);
  ReferenceStream stream(plan);
  ReferenceSample r;
  size_t n = 0;
  while (stream.next(r)) {
    ++n;
    ASSERT_EQ(r.q, start) << n;
  }
  EXPECT_EQ(n, plan.cycles);
  EXPECT_EQ(stream.index(), plan.cycles);
}

PathProgram strokeOut(double period_s) {
  PathProgram p;
  Segment c, d;
  c.type = Segment::Type::kCosine;
  c.stroke = {0.0, 0.01, 0.02};
  c.period_s = period_s;
  d.duration_s = 0.05;
  p.segments = {d, c, d};
  return p;
}

// A block 5 times over: its first two repetitions are the written-out program's samples
// to the bit, the later ones the second's; the check plans two.
TEST_F(StreamedPlan, ARepeatBlockRepeatsItsSecondRepetitionToTheBit) {
  PathProgram repeated = strokeOut(0.4), written;
  repeated.repeats.push_back({1, 2, 5});
  written.segments = {repeated.segments[0]};
  for (int r = 0; r < 5; ++r)
    written.segments.insert(written.segments.end(), {repeated.segments[1], repeated.segments[2]});
  const Plan plan = planProgram(repeated, numeric, start, 20, 1e-3);
  const Plan flat = planProgram(written, numeric, start, 20, 1e-3);
  EXPECT_EQ(plan.cycles, flat.cycles);
  EXPECT_LT(plan.checked_poses, flat.checked_poses * 3 / 5);
  const std::vector<ReferenceSample> a = test::samplesOf(plan), b = test::samplesOf(flat);
  ASSERT_EQ(a.size(), b.size());
  const size_t rep = 450, first = 50;  // poses of one repetition, of the first dwell
  for (size_t k = 0; k < first + 2 * rep; ++k) {
    ASSERT_EQ(a[k].q, b[k].q) << k;
    ASSERT_EQ(a[k].cartesian, b[k].cartesian) << k;
  }
  for (size_t k = first + 2 * rep; k < first + 5 * rep; ++k) {
    ASSERT_EQ(a[k].cartesian, a[k - rep].cartesian) << k;
    ASSERT_LT((a[k].q - b[k].q).cwiseAbs().maxCoeff(), 1e-9) << k;
    ASSERT_EQ(a[k].segment, b[k].segment - 2 * static_cast<int>((k - first) / rep)) << k;
  }
}

// A million repetitions of a 0.4 s stroke: 4.6 days of samples, checked as two.
TEST_F(StreamedPlan, AMillionRepetitionsAreCheckedAsTwo) {
  PathProgram once = strokeOut(0.4), many = strokeOut(0.4);
  once.repeats.push_back({1, 2, 2});
  many.repeats.push_back({1, 2, 1'000'000});
  const Plan two = planProgram(once, numeric, start, 20, 1e-3);
  const Plan million = planProgram(many, numeric, start, 20, 1e-3);
  EXPECT_EQ(million.checked_poses, two.checked_poses);
  EXPECT_EQ(million.cycles - two.cycles, 999'998u * 450u);
}

std::string programFile(const std::string& segments) {
  const auto path = std::filesystem::path(hil::test::scratchPath("repeat.yaml"));
  std::ofstream(path) << "program:\n  segments:\n" << segments;
  return path.string();
}

void expectProgramError(const std::string& segments, const std::string& key) {
  const std::string path = programFile(segments);
  try {
    (void)loadProgram(path);
    ADD_FAILURE() << "loaded " << segments;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), key) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(RepeatBlocks, AreReadWithTheirCountAndRefusedWithFileAndKey) {
  const std::string path = programFile(
      "    - {type: dwell, duration_s: 86400}\n"
      "    - repeat: {times: 3, segments: [{type: dwell, duration_s: 1}, "
      "{type: cosine, stroke_mm: [0, 0, 10], period_s: 2}]}\n"
      "    - {type: dwell, duration_s: 1, tag: rest}\n");
  const PathProgram p = loadProgram(path);
  std::filesystem::remove(path);
  ASSERT_EQ(p.segments.size(), 4u);
  ASSERT_EQ(p.repeats.size(), 1u);
  EXPECT_EQ(p.repeats[0].first, 1u);
  EXPECT_EQ(p.repeats[0].count, 2u);
  EXPECT_EQ(p.repeats[0].times, 3u);
  EXPECT_EQ(p.segments[2].type, Segment::Type::kCosine);
  expectProgramError("    - repeat: {times: 0, segments: [{type: dwell, duration_s: 1}]}\n",
                     "program.segments[0].repeat.times");
  expectProgramError("    - repeat: {segments: [{type: dwell, duration_s: 1}]}\n",
                     "program.segments[0].repeat.times");
  expectProgramError("    - repeat: {times: 2, segments: []}\n",
                     "program.segments[0].repeat.segments");
  expectProgramError("    - repeat: {times: 2, segments: [{type: dwell, duration_s: 1, tag: x}]}\n",
                     "program.segments[0].repeat.segments[0].tag");
  expectProgramError("    - repeat: {times: 2, segments: [{repeat: {times: 2, segments: []}}]}\n",
                     "program.segments[0].repeat.segments[0].repeat");
  expectProgramError(
      "    - repeat: {times: 2, segments: [{type: dwell, duration_s: 1}]}\n"
      "      type: dwell\n",
      "program.segments[0].type");
}

}  // namespace
}  // namespace hil::ctl
