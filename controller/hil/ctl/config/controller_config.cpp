#include "hil/ctl/config/controller_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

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

// One --set KEY=VALUE: KEY at its dots, VALUE parsed.
struct Setting {
  std::string text;  // KEY=VALUE, for the messages
  std::vector<std::string> key;
  YAML::Node value;
};

Setting parseSetting(const std::string& file, const std::string& text) {
  Setting s{text, {}, {}};
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(file, "--set " + text, "expected KEY=VALUE (e.g. dob.dpf_tau_s=0.02)");
  }
  std::stringstream key(text.substr(0, eq));
  for (std::string part; std::getline(key, part, '.');) {
    if (part.empty()) throw ConfigError(file, "--set " + text, "an empty key between dots");
    s.key.push_back(part);
  }
  try {
    s.value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, "--set " + text, std::string("the value is no YAML: ") + e.what());
  }
  return s;
}

// Sets `s` in the document `node` belongs to (a YAML::Node refers to it): the mappings
// on its way made where missing, a list's item by its index.
void applySetting(YAML::Node node, const Setting& s, const std::string& file) {
  for (size_t i = 0; i < s.key.size(); ++i) {
    const std::string& part = s.key[i];
    const bool last = i + 1 == s.key.size();
    if (node.IsSequence()) {
      size_t index = 0;
      const char* end = part.data() + part.size();
      const auto parsed = std::from_chars(part.data(), end, index);
      if (parsed.ec != std::errc() || parsed.ptr != end || index >= node.size()) {
        throw ConfigError(
            file, "--set " + s.text,
            "'" + part + "' is no index of its list of " + std::to_string(node.size()));
      }
      if (last) {
        node[index] = s.value;
        return;
      }
      node.reset(node[index]);
    } else if (node.IsScalar()) {
      throw ConfigError(file, "--set " + s.text, "'" + part + "' is in no mapping");
    } else if (last) {
      node[part] = s.value;
      return;
    } else {
      if (!node[part]) node[part] = YAML::Node(YAML::NodeType::Map);
      node.reset(node[part]);
    }
  }
}

// The settings over the file: `law` first (it decides which blocks are read), then the
// others, but one for a block of another law's (not in `keys`) is said and left out.
void applySettings(const YamlReader& root, const std::vector<std::string>& texts,
                   std::vector<std::string> keys) {
  std::vector<Setting> settings;
  for (const std::string& t : texts) settings.push_back(parseSetting(root.file(), t));
  for (const Setting& s : settings) {
    if (s.key.front() == "law") applySetting(root.node(), s, root.file());
  }
  const std::string law = root.text("law", "conventional");
  const std::vector<std::string>& own = findLaw(root, law).keys;
  keys.insert(keys.end(), own.begin(), own.end());
  for (const Setting& s : settings) {
    const std::string& block = s.key.front();
    if (block == "law") continue;
    if (std::find(keys.begin(), keys.end(), block) == keys.end() && someLawReads(block)) {
      std::fprintf(stderr, "hil-controller: --set %s ignored: law '%s' reads no %s: block\n",
                   s.text.c_str(), law.c_str(), block.c_str());
      continue;
    }
    applySetting(root.node(), s, root.file());
  }
}

const std::vector<std::string> kCommonKeys{"robot_urdf",       "kinematics",         "law",
                                           "profiler_samples", "feedback_timeout_s", "limits",
                                           "gravity_mps2"};

}  // namespace

ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::vector<std::string>& settings) {
  const YamlReader root = YamlReader::load(path);
  applySettings(root, settings, kCommonKeys);
  ControllerConfig c;
  c.file = path;
  c.law_name = root.text("law", "conventional");
  const LawKind& law = findLaw(root, c.law_name);
  std::vector<std::string> keys = kCommonKeys;
  keys.insert(keys.end(), law.keys.begin(), law.keys.end());
  root.onlyKeys(keys);
  c.robot = loadRobotDescription(root.path("robot_urdf"));
  if (root.has("gravity_mps2")) c.gravity = vec3(root, "gravity_mps2", 1.0, 100.0);
  c.kinematics = readKinematics(root.child("kinematics"), c.robot.dof());
  c.profiler_samples = static_cast<int>(root.integer("profiler_samples", 1, 10000, 100));
  c.feedback_timeout_s = root.number("feedback_timeout_s", 0.001, 60.0, 1.0);
  if (root.has("limits")) readLimits(root.child("limits"), c);
  c.law = law.read(root, c.robot);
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
