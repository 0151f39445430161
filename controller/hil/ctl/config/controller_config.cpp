#include "hil/ctl/config/controller_config.h"

#include <cmath>

#include "hil/util/yaml_reader.h"

namespace hil::ctl {
namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d vec3(const YamlReader& r, const std::string& key, double scale, double lim) {
  const auto v = r.numbers(key, 3, -lim, lim);
  return Eigen::Vector3d(v[0], v[1], v[2]) * scale;
}
}  // namespace

ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::string& tracker_calibration) {
  const YamlReader root = YamlReader::load(path);
  root.onlyKeys({"robot_urdf", "kinematics", "law", "dob", "profiler_samples", "feedback_timeout_s",
                 "limits", "velocity_filter_hz", "feedforward", "joints", "tracker",
                 "identified_stiffness"});
  ControllerConfig c;
  c.file = path;
  c.robot = loadRobotDescription(root.path("robot_urdf"));
  const size_t n = c.robot.dof();

  const YamlReader kin = root.child("kinematics");
  kin.onlyKeys({"dh", "tool"});
  const auto rows = kin.list("dh");
  if (rows.size() != n) kin.fail("dh", "needs one row per URDF joint (" + std::to_string(n) + ")");
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].onlyKeys({"d_m", "a_m", "alpha_deg", "theta_offset_deg"});
    c.dh.push_back({rows[i].number("d_m", -10, 10), rows[i].number("a_m", -10, 10),
                    rows[i].number("alpha_deg", -360, 360) * kDeg,
                    rows[i].number("theta_offset_deg", -360, 360, 0.0) * kDeg});
  }
  const YamlReader tool = kin.child("tool");
  tool.onlyKeys({"xyz_m", "rpy_deg"});
  const Eigen::Vector3d rpy = vec3(tool, "rpy_deg", kDeg, 360);
  c.tool.translation() = vec3(tool, "xyz_m", 1.0, 10);
  c.tool.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();

  const std::string law = root.text("law", "conventional");
  if (law == "conventional") {
    c.law = ControllerConfig::Law::kConventional;
  } else if (law == "dob-dpf") {
    c.law = ControllerConfig::Law::kDobDpf;
  } else if (law == "tracker-dpf") {
    c.law = ControllerConfig::Law::kTrackerDpf;
  } else if (law == "fully-closed") {
    c.law = ControllerConfig::Law::kFullyClosed;
  } else {
    root.fail("law", "unknown law '" + law +
                         "' (known: conventional, dob-dpf, tracker-dpf, fully-closed)");
  }
  if (root.has("tracker")) {
    const YamlReader t = root.child("tracker");
    t.onlyKeys({"calibration", "t1_in_flange_m", "stale_after_s"});
    c.tracker_stale_s = t.number("stale_after_s", 0.001, 10.0, c.tracker_stale_s);
    c.tracker_calibration_file =
        tracker_calibration.empty() ? t.path("calibration") : tracker_calibration;
    c.t1_in_flange = vec3(t, "t1_in_flange_m", 1.0, 1.0);
  } else if (c.usesTracker()) {
    root.fail("tracker", "law '" + law + "' needs the tracker's calibration and T1's mounting");
  }
  if (c.usesTracker()) c.tracker_calibration = loadTrackerCalibration(c.tracker_calibration_file);
  if (root.has("dob")) {
    const YamlReader dob = root.child("dob");
    dob.onlyKeys({"q_cutoff_hz", "dpf_tau_s"});
    c.dob_cutoff_hz = dob.number("q_cutoff_hz", 0.1, 400.0, c.dob_cutoff_hz);
    c.dpf_tau_s = dob.number("dpf_tau_s", 1e-4, 1e3, c.dpf_tau_s);
  }
  c.profiler_samples = static_cast<int>(root.integer("profiler_samples", 1, 10000, 100));
  c.feedback_timeout_s = root.number("feedback_timeout_s", 0.001, 60.0, 1.0);
  if (root.has("limits")) {
    const YamlReader l = root.child("limits");
    l.onlyKeys({"max_joint_speed_rad_s", "max_following_error_rad"});
    c.max_joint_speed_rad_s = l.number("max_joint_speed_rad_s", 0.01, 1000.0, 10.0);
    c.max_following_error_rad = l.number("max_following_error_rad", 1e-5, 10.0, 0.2);
  }
  c.loop.velocity_filter_hz = root.number("velocity_filter_hz", 1.0, 1e5, 200.0);
  if (root.has("feedforward")) {
    const YamlReader ff = root.child("feedforward");
    ff.onlyKeys({"dynamics", "deflection_compensation", "velocity"});
    c.loop.dynamics_feedforward = ff.boolean("dynamics", true);
    c.loop.deflection_compensation = ff.boolean("deflection_compensation", true);
    c.loop.velocity_feedforward = ff.boolean("velocity", true);
  }
  if (c.usesTracker() && c.loop.deflection_compensation) {
    root.fail(
        "feedforward",
        "deflection_compensation must be false with law '" + law +
            "': the tracker sees the self-weight deflection, adding G/k would count it twice");
  }
  const auto joints = root.list("joints");
  if (joints.size() != n)
    root.fail("joints", "needs one entry per URDF joint (" + std::to_string(n) + ")");
  for (const YamlReader& j : joints) {
    j.onlyKeys(
        {"kp", "kv", "ki", "integrator_limit_nm", "stiffness_nm_per_rad", "rotor_inertia_kgm2"});
    JointGains g;
    g.kp = j.number("kp", 0.0, 1e4);
    g.kv = j.number("kv", 0.0, 1e6);
    g.ki = j.number("ki", 0.0, 1e8);
    g.integrator_limit = j.number("integrator_limit_nm", 0.0, 1e5, 50.0);
    g.stiffness = j.number("stiffness_nm_per_rad", 1.0, 1e9);
    g.rotor_inertia = j.number("rotor_inertia_kgm2", 0.0, 1.0, 0.0);
    c.gains.push_back(g);
  }
  // The stiffness identified by `hilctl experiment stiffness` replaces the joints' figures.
  if (root.has("identified_stiffness")) {
    const std::string file = root.path("identified_stiffness");
    const YamlReader id = YamlReader::load(file);
    id.onlyKeys({"stiffness_nm_per_rad", "configured_nm_per_rad", "identified_by"});
    const YAML::Node k = id.node()["stiffness_nm_per_rad"];
    if (!k.IsSequence() || k.size() != n) {
      id.fail("stiffness_nm_per_rad", "needs one entry per joint (" + std::to_string(n) + ")");
    }
    for (size_t i = 0; i < n; ++i) {
      if (k[i].IsNull()) continue;  // not identified: the joint keeps its figure above
      const double v = k[i].as<double>(0.0);
      if (!std::isfinite(v) || v < 1.0 || v > 1e9) {
        id.fail("stiffness_nm_per_rad", "entry " + std::to_string(i + 1) +
                                            " must be a stiffness in [1, 1e9] N m/rad or null");
      }
      c.gains[i].stiffness = v;
    }
  }
  return c;
}

PathProgram loadProgram(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  const YamlReader prog = root.child("program");
  PathProgram p;
  const Eigen::Vector3d dir = prog.has("tool_direction") ? vec3(prog, "tool_direction", 1.0, 10)
                                                         : Eigen::Vector3d(0, 0, -1);
  if (dir.norm() < 1e-6) prog.fail("tool_direction", "must not be zero");
  for (const YamlReader& s : prog.list("segments")) {
    Segment seg;
    seg.tool_dir = dir;
    const std::string type = s.text("type");
    seg.tag = s.text("tag", "");
    if (type == "dwell") {
      s.onlyKeys({"type", "duration_s", "tag", "dither_rad", "dither_hz"});
      seg.type = Segment::Type::kDwell;
      seg.duration_s = s.number("duration_s", 0.0, 3600.0);
      if (s.has("dither_rad")) {
        const YAML::Node d = s.node()["dither_rad"];
        if (!d.IsSequence()) s.fail("dither_rad", "expected one amplitude per joint");
        seg.dither_rad = s.numbers("dither_rad", d.size(), 0.0, 0.05);
        seg.dither_hz = s.number("dither_hz", 0.01, 100.0);
        const double periods = seg.duration_s * seg.dither_hz;
        if (std::abs(periods - std::round(periods)) > 1e-6) {
          s.fail("duration_s", "a dithered dwell must last a whole number of dither periods");
        }
      }
    } else if (type == "linear") {
      s.onlyKeys({"type", "to_mm", "feed_mm_s", "tool_direction", "tag"});
      seg.type = Segment::Type::kLinear;
      seg.to = vec3(s, "to_mm", 1e-3, 1e4);
      seg.feed = s.number("feed_mm_s", 0.01, 5000.0) * 1e-3;
      if (s.has("tool_direction")) seg.tool_dir = vec3(s, "tool_direction", 1.0, 10);
      if (seg.tool_dir.norm() < 1e-6) s.fail("tool_direction", "must not be zero");
    } else if (type == "circle") {
      s.onlyKeys({"type", "center_mm", "radius_mm", "feed_mm_s", "turns", "tag"});
      seg.type = Segment::Type::kCircle;
      seg.center = vec3(s, "center_mm", 1e-3, 1e4);
      seg.radius = s.number("radius_mm", 0.1, 1e4) * 1e-3;
      seg.feed = s.number("feed_mm_s", 0.01, 5000.0) * 1e-3;
      seg.turns = s.number("turns", 0.01, 100.0, 1.0);
    } else {
      s.fail("type", "unknown segment type '" + type + "' (dwell, linear, circle)");
    }
    p.segments.push_back(seg);
  }
  if (p.segments.empty()) prog.fail("segments", "the program is empty");
  return p;
}

}  // namespace hil::ctl
