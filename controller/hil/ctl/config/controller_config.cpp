#include "hil/ctl/config/controller_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hil/ctl/control/law_factory.h"
#include "hil/ctl/kinematics/numeric_ik.h"
#include "hil/ctl/kinematics/paper_ik.h"
#include "hil/util/yaml_reader.h"
#include "hil/util/yaml_shapes.h"

namespace hil::ctl {
namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d vec3(const YamlReader& r, const std::string& key, double scale, double lim) {
  const auto v = r.numbers(key, 3, -lim, lim);
  return Eigen::Vector3d(v[0], v[1], v[2]) * scale;
}

// `kinematics: {solver: numeric, task: position | position_and_direction}` - damped least
// squares on the URDF chain, for any arm.
KinematicsBuilder readNumericKinematics(const YamlReader& kin) {
  kin.onlyKeys({"solver", "task"});
  const std::string name = kin.text("task", "position_and_direction");
  const std::optional<IkTask> task = ikTaskFromName(name);
  if (!task) kin.fail("task", "must be position or position_and_direction, not '" + name + "'");
  return [t = *task](const RigidBodyModel& m) { return std::make_unique<NumericIk>(m, t); };
}

// `kinematics: {solver: paper, dh: [...], tool: {...}}` - the DOB-DPF paper's closed
// form on its DH table (the default with a DH table).
KinematicsBuilder readKinematics(const YamlReader& kin, size_t n) {
  const std::string solver = kin.text("solver", kin.has("dh") ? "paper" : "numeric");
  if (solver == "numeric") return readNumericKinematics(kin);
  if (solver != "paper") kin.fail("solver", "must be paper or numeric, not '" + solver + "'");
  kin.onlyKeys({"solver", "dh", "tool"});
  const auto rows = kin.list("dh");
  if (rows.size() != n) kin.fail("dh", "needs one row per URDF joint (" + std::to_string(n) + ")");
  std::vector<DhRow> dh;
  for (const YamlReader& r : rows) {
    r.onlyKeys({"d_m", "a_m", "alpha_deg", "theta_offset_deg"});
    dh.push_back({r.number("d_m", -10, 10), r.number("a_m", -10, 10),
                  r.number("alpha_deg", -360, 360) * kDeg,
                  r.number("theta_offset_deg", -360, 360, 0.0) * kDeg});
  }
  const Eigen::Isometry3d t = readPose(kin.child("tool"));
  try {
    const PaperIk check{DhKinematics(dh, t)};
  } catch (const std::invalid_argument& e) {
    kin.fail("dh", e.what());
  }
  return [dh, t](const RigidBodyModel&) { return std::make_unique<PaperIk>(DhKinematics(dh, t)); };
}

void readLimits(const YamlReader& l, ControllerConfig& c) {
  l.onlyKeys({"max_joint_speed_rad_s", "max_following_error_rad"});
  c.max_joint_speed_rad_s = l.number("max_joint_speed_rad_s", 0.01, 1000.0, 10.0);
  c.max_following_error_rad = l.number("max_following_error_rad", 1e-5, 10.0, 0.2);
}

// A setting for another law is not an error (an experiment passes its calibration to
// every controller it runs), but it is said.
void reportUnusedOverrides(const LawOverrides& o, const std::string& law) {
  if (o.dpf_tau_s > 0.0 && !o.dpf_tau_taken) {
    std::fprintf(stderr, "hil-controller: --dpf-tau ignored: law '%s' has no DPF filter\n",
                 law.c_str());
  }
  if (!o.tracker_calibration.empty() && !o.tracker_calibration_taken) {
    std::fprintf(stderr,
                 "hil-controller: --tracker-calibration ignored: law '%s' uses no tracker\n",
                 law.c_str());
  }
}

}  // namespace

ControllerConfig loadControllerConfig(const std::string& path, LawOverrides overrides) {
  const YamlReader root = YamlReader::load(path);
  ControllerConfig c;
  c.file = path;
  c.law_name = root.text("law", "conventional");
  const LawKind& law = findLaw(root, c.law_name);
  std::vector<std::string> keys{"robot_urdf",       "kinematics",         "law",
                                "profiler_samples", "feedback_timeout_s", "limits",
                                "gravity_mps2"};
  keys.insert(keys.end(), law.keys.begin(), law.keys.end());
  root.onlyKeys(keys);
  c.robot = loadRobotDescription(root.path("robot_urdf"));
  if (root.has("gravity_mps2")) c.gravity = vec3(root, "gravity_mps2", 1.0, 100.0);
  c.kinematics = readKinematics(root.child("kinematics"), c.robot.dof());
  c.profiler_samples = static_cast<int>(root.integer("profiler_samples", 1, 10000, 100));
  c.feedback_timeout_s = root.number("feedback_timeout_s", 0.001, 60.0, 1.0);
  if (root.has("limits")) readLimits(root.child("limits"), c);
  c.law = law.read(root, c.robot, overrides);
  reportUnusedOverrides(overrides, c.law_name);
  return c;
}

namespace {

void readDwell(const YamlReader& s, Segment& seg) {
  s.onlyKeys({"type", "duration_s", "tag", "dither_rad", "dither_hz"});
  seg.type = Segment::Type::kDwell;
  seg.duration_s = s.number("duration_s", 0.0, 7.0 * 86400.0);  // up to a week
  if (!s.has("dither_rad")) return;
  const YAML::Node d = s.node()["dither_rad"];
  if (!d.IsSequence()) s.fail("dither_rad", "expected one amplitude per joint");
  seg.dither_rad = s.numbers("dither_rad", d.size(), 0.0, 0.05);
  seg.dither_hz = s.number("dither_hz", 0.01, 100.0);
  const double periods = seg.duration_s * seg.dither_hz;
  if (std::abs(periods - std::round(periods)) > 1e-6) {
    s.fail("duration_s", "a dithered dwell must last a whole number of dither periods");
  }
}

void readLinear(const YamlReader& s, Segment& seg) {
  s.onlyKeys({"type", "to_mm", "feed_mm_s", "tool_direction", "tag"});
  seg.type = Segment::Type::kLinear;
  seg.to = vec3(s, "to_mm", 1e-3, 1e4);
  seg.feed = s.number("feed_mm_s", 0.01, 5000.0) * 1e-3;
  if (s.has("tool_direction")) seg.tool_dir = vec3(s, "tool_direction", 1.0, 10);
  if (seg.tool_dir.norm() < 1e-6) s.fail("tool_direction", "must not be zero");
}

void readCircle(const YamlReader& s, Segment& seg) {
  s.onlyKeys({"type", "center_mm", "radius_mm", "feed_mm_s", "turns", "tag"});
  seg.type = Segment::Type::kCircle;
  seg.center = vec3(s, "center_mm", 1e-3, 1e4);
  seg.radius = s.number("radius_mm", 0.1, 1e4) * 1e-3;
  seg.feed = s.number("feed_mm_s", 0.01, 5000.0) * 1e-3;
  seg.turns = s.number("turns", 0.01, 100.0, 1.0);
}

void readQuintic(const YamlReader& s, Segment& seg) {
  s.onlyKeys({"type", "to_mm", "duration_s", "tool_direction", "tag"});
  seg.type = Segment::Type::kQuintic;
  seg.to = vec3(s, "to_mm", 1e-3, 1e4);
  seg.duration_s = s.number("duration_s", 0.01, 3600.0);
  if (s.has("tool_direction")) seg.tool_dir = vec3(s, "tool_direction", 1.0, 10);
  if (seg.tool_dir.norm() < 1e-6) s.fail("tool_direction", "must not be zero");
}

void readCosine(const YamlReader& s, Segment& seg) {
  s.onlyKeys({"type", "stroke_mm", "period_s", "cycles", "tag"});
  seg.type = Segment::Type::kCosine;
  seg.stroke = vec3(s, "stroke_mm", 1e-3, 1e4);
  seg.period_s = s.number("period_s", 0.01, 3600.0);
  seg.cycles = s.number("cycles", 0.5, 1000.0, 1.0);
  if (std::abs(2.0 * seg.cycles - std::round(2.0 * seg.cycles)) > 1e-9) {
    s.fail("cycles", "must be a multiple of 0.5 (the stroke ends at rest)");
  }
}

}  // namespace

namespace {

Segment readSegment(const YamlReader& s, const Eigen::Vector3d& dir) {
  using Reader = void (*)(const YamlReader&, Segment&);
  static const std::vector<std::pair<std::string, Reader>> kinds{{"dwell", readDwell},
                                                                 {"linear", readLinear},
                                                                 {"circle", readCircle},
                                                                 {"cosine", readCosine},
                                                                 {"quintic", readQuintic}};
  Segment seg;
  seg.tool_dir = dir;
  const std::string type = s.text("type");
  seg.tag = s.text("tag", "");
  const auto kind =
      std::find_if(kinds.begin(), kinds.end(), [&](const auto& k) { return k.first == type; });
  if (kind == kinds.end()) {
    s.fail("type", "unknown segment type '" + type +
                       "' (dwell, linear, circle, cosine, quintic; or a repeat: block)");
  }
  kind->second(s, seg);
  return seg;
}

// `- repeat: {times: N, segments: [...]}`: its segments N times over.
void readRepeat(const YamlReader& item, const Eigen::Vector3d& dir, PathProgram& p) {
  item.onlyKeys({"repeat"});
  const YamlReader r = item.child("repeat");
  r.onlyKeys({"times", "segments"});
  RepeatBlock block;
  block.first = p.segments.size();
  block.times = static_cast<uint64_t>(r.integer("times", 1, 1'000'000'000));
  for (const YamlReader& s : r.list("segments")) {
    if (s.has("repeat")) s.fail("repeat", "repeat: blocks do not nest (multiply their times)");
    if (s.has("tag")) {
      s.fail("tag",
             "a segment inside a repeat: block has no window (it would have one per "
             "repetition); tag a segment outside it");
    }
    p.segments.push_back(readSegment(s, dir));
  }
  block.count = p.segments.size() - block.first;
  if (block.count == 0) r.fail("segments", "a repeat: block needs at least one segment");
  p.repeats.push_back(block);
}

}  // namespace

PathProgram loadProgram(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  const YamlReader prog = root.child("program");
  PathProgram p;
  const Eigen::Vector3d dir = prog.has("tool_direction") ? vec3(prog, "tool_direction", 1.0, 10)
                                                         : Eigen::Vector3d(0, 0, -1);
  if (dir.norm() < 1e-6) prog.fail("tool_direction", "must not be zero");
  for (const YamlReader& s : prog.list("segments")) {
    if (s.has("repeat")) {
      readRepeat(s, dir, p);
    } else {
      p.segments.push_back(readSegment(s, dir));
    }
  }
  if (p.segments.empty()) prog.fail("segments", "the program is empty");
  return p;
}

}  // namespace hil::ctl
