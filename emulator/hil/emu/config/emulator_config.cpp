#include "hil/emu/config/emulator_config.h"

#include <cmath>

#include "hil/faults/fault_schedule_file.h"
#include "hil/robot/robot_description.h"
#include "hil/util/yaml_reader.h"

namespace hil::emu {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d pose(const YamlReader& r) {
  r.onlyKeys({"xyz_m", "rpy_deg"});
  const auto xyz = r.numbers("xyz_m", 3, -100.0, 100.0);
  const auto rpy = r.numbers("rpy_deg", 3, -360.0, 360.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  t.linear() = (Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

Eigen::Vector3d vec3(const YamlReader& r, const std::string& key, double lim) {
  const auto v = r.numbers(key, 3, -lim, lim);
  return {v[0], v[1], v[2]};
}

}  // namespace

EmulatorConfig loadEmulatorConfig(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  root.onlyKeys({"robot", "timing", "watchdog_periods", "watchdog_reaction", "quick_stop_s",
                 "latency", "faults", "command_range_v", "history_samples", "home_rad", "payload",
                 "joints", "drive", "tracker", "as_built"});
  EmulatorConfig c;
  c.file = path;

  const YamlReader robot = root.child("robot");
  robot.onlyKeys({"urdf"});
  c.plant.robot = loadRobotDescription(robot.path("urdf"));
  const size_t n = c.plant.robot.dof();
  if (n > static_cast<size_t>(kMaxJoints))
    robot.fail("urdf", "more joints than the emulator supports");

  const YamlReader timing = root.child("timing");
  timing.onlyKeys({"mode", "control_period_s", "substeps"});
  const std::string mode = timing.text("mode", "lockstep");
  if (mode == "lockstep") {
    c.timing_mode = TimingMode::kLockstep;
  } else if (mode == "realtime") {
    c.timing_mode = TimingMode::kRealtime;
  } else {
    timing.fail("mode", "must be 'lockstep' or 'realtime', not '" + mode + "'");
  }
  const double period = timing.number("control_period_s", 1e-4, 0.1, 1e-3);
  c.control_period_ns = std::llround(period * 1e9);
  c.plant.substeps_per_period = static_cast<int>(timing.integer("substeps", 1, 1000, 10));
  c.plant.substep = period / c.plant.substeps_per_period;

  c.watchdog_periods = static_cast<uint32_t>(root.integer("watchdog_periods", 1, 100000, 20));
  const std::string reaction = root.text("watchdog_reaction", "torque_off");
  if (reaction == "torque_off") {
    c.watchdog_reaction = WatchdogReaction::kTorqueOff;
  } else if (reaction == "quick_stop") {
    c.watchdog_reaction = WatchdogReaction::kQuickStop;
  } else if (reaction == "hold_last") {
    c.watchdog_reaction = WatchdogReaction::kHoldLast;
  } else {
    root.fail("watchdog_reaction",
              "must be torque_off, quick_stop or hold_last, not '" + reaction + "'");
  }
  c.quick_stop_s = root.number("quick_stop_s", 0.001, 10.0, 0.2);
  if (root.has("latency")) {
    const YamlReader lat = root.child("latency");
    lat.onlyKeys({"command_periods", "command_jitter_periods", "feedback_periods",
                  "feedback_jitter_periods", "seed"});
    c.latency.command_periods = static_cast<int>(lat.integer("command_periods", 0, 50, 0));
    c.latency.command_jitter_periods =
        static_cast<int>(lat.integer("command_jitter_periods", 0, 50, 0));
    c.latency.feedback_periods = static_cast<int>(lat.integer("feedback_periods", 0, 50, 0));
    c.latency.feedback_jitter_periods =
        static_cast<int>(lat.integer("feedback_jitter_periods", 0, 50, 0));
    c.latency.seed = static_cast<uint64_t>(lat.integer("seed", 0, INT64_MAX, 1));
  }
  if (root.has("faults")) c.faults = readFaultSchedule(root.child("faults"));
  c.command_range_v = root.number("command_range_v", 0.0, 1000.0, 12.0);
  c.history_samples = static_cast<size_t>(root.integer("history_samples", 16, 1 << 22, 65536));

  const auto home = root.numbers("home_rad", n, -2.0 * M_PI, 2.0 * M_PI);
  for (size_t i = 0; i < n; ++i) {
    const auto& j = c.plant.robot.joints[i];
    if (home[i] < j.lower || home[i] > j.upper) {
      root.fail("home_rad[" + std::to_string(i) + "]", "outside the limits of " + j.name);
    }
    c.home[i] = home[i];
  }

  if (root.has("payload")) {
    const YamlReader p = root.child("payload");
    p.onlyKeys({"com_in_flange_m", "radius_m", "length_m"});
    c.plant.payload.com_in_flange = vec3(p, "com_in_flange_m", 1.0);
    c.plant.payload.radius = p.number("radius_m", 0.0, 1.0, c.plant.payload.radius);
    c.plant.payload.length = p.number("length_m", 0.0, 2.0, c.plant.payload.length);
  }

  const YamlReader drive = root.child("drive");
  drive.onlyKeys({"voltage_limit_v", "dac_bits", "current_loop_time_constant_s"});
  const double vlim = drive.number("voltage_limit_v", 0.1, 100.0, 10.0);
  const int dac_bits = static_cast<int>(drive.integer("dac_bits", 0, 24, 16));
  const double tau_c = drive.number("current_loop_time_constant_s", 0.0, 0.1, 0.0);

  const auto joints = root.list("joints");
  if (joints.size() != n) {
    root.fail("joints", "lists " + std::to_string(joints.size()) + " joints, the URDF has " +
                            std::to_string(n));
  }
  for (const YamlReader& j : joints) {
    j.onlyKeys({"gear_ratio", "rated_torque_nm", "rotor_inertia_kgm2", "stiffness_nm_per_rad",
                "spring_damping_nms_per_rad", "coulomb_friction_nm", "viscous_friction_nms_per_rad",
                "encoder_counts_per_rev", "brake"});
    JointDriveTrain t;
    t.gear_ratio = j.number("gear_ratio", 1.0, 10000.0);
    t.rotor_inertia = j.number("rotor_inertia_kgm2", 1e-9, 1.0);
    t.stiffness = j.number("stiffness_nm_per_rad", 1.0, 1e8);
    t.spring_damping = j.number("spring_damping_nms_per_rad", 0.0, 1e6, 0.0);
    t.coulomb_friction = j.number("coulomb_friction_nm", 0.0, 1e4, 0.0);
    t.viscous_friction = j.number("viscous_friction_nms_per_rad", 0.0, 1e4, 0.0);
    t.current_loop_time_constant = tau_c;
    t.brake = j.boolean("brake", true);
    // Explicit spring coupling is stable for omega h < 2 (BULLET-NOTES); refuse a
    // substep that is not comfortably below, judged on the rotor side alone.
    const double omega = std::sqrt(t.stiffness / t.reflectedInertia());
    if (omega * c.plant.substep > 0.5) {
      j.fail("stiffness_nm_per_rad", "too stiff for the substep of " +
                                         std::to_string(c.plant.substep) +
                                         " s: raise timing.substeps");
    }
    c.plant.joints.push_back(t);
    DriveParams d;
    d.rated_torque = j.number("rated_torque_nm", 1e-6, 1e4);
    d.voltage_limit = vlim;
    d.dac_bits = dac_bits;
    c.drives.push_back(d);
    EncoderParams e;
    e.counts_per_rev =
        static_cast<uint64_t>(j.integer("encoder_counts_per_rev", 4, int64_t{1} << 40));
    e.gear_ratio = t.gear_ratio;
    c.encoders.push_back(e);
  }

  if (root.has("tracker")) {
    const YamlReader t = root.child("tracker");
    t.onlyKeys({"enabled", "rate_hz", "latency_s", "noise_m", "t1_in_flange_m", "base_station",
                "seed", "worktable_m"});
    c.tracker.enabled = t.boolean("enabled", true);
    const double rate = t.number("rate_hz", 1.0, 1e5, 250.0);
    c.tracker.period_ns = std::llround(1e9 / rate);
    c.tracker.latency_ns = std::llround(t.number("latency_s", 0.0, 0.2, 0.004) * 1e9);
    c.tracker.noise_m = t.number("noise_m", 0.0, 0.1, 1e-4);
    if (t.has("t1_in_flange_m")) c.tracker.t1_in_flange = vec3(t, "t1_in_flange_m", 1.0);
    if (t.has("base_station")) c.tracker.base_station = pose(t.child("base_station"));
    if (t.has("worktable_m")) {
      // T2 the worktable's origin, T3 on its x axis, T4 in its xy plane (Fig. 8).
      const YamlReader w = t.child("worktable_m");
      w.onlyKeys({"t2", "t3", "t4"});
      c.tracker.worktable_count = kMaxWorktableTrackers;
      c.tracker.worktable = {vec3(w, "t2", 5.0), vec3(w, "t3", 5.0), vec3(w, "t4", 5.0)};
    }
    c.tracker.seed = static_cast<uint64_t>(t.integer("seed", 0, INT64_MAX, 1));
  } else {
    c.tracker.enabled = false;
  }

  if (root.has("as_built")) {
    const YamlReader a = root.child("as_built");
    a.onlyKeys({"seed", "mass_rel", "com_m", "inertia_rel", "stiffness_rel", "friction_rel",
                "encoder_offset_rad", "drive_gain_rel", "drive_offset_v"});
    auto& s = c.as_built;
    s.seed = static_cast<uint64_t>(a.integer("seed", 0, INT64_MAX, 1));
    s.mass_rel = a.number("mass_rel", 0.0, 0.3, 0.0);
    s.com_m = a.number("com_m", 0.0, 0.05, 0.0);
    s.inertia_rel = a.number("inertia_rel", 0.0, 0.3, 0.0);
    s.stiffness_rel = a.number("stiffness_rel", 0.0, 0.3, 0.0);
    s.friction_rel = a.number("friction_rel", 0.0, 0.5, 0.0);
    s.encoder_offset_rad = a.number("encoder_offset_rad", 0.0, 1.0, 0.0);
    s.drive_gain_rel = a.number("drive_gain_rel", 0.0, 0.2, 0.0);
    s.drive_offset_v = a.number("drive_offset_v", 0.0, 0.5, 0.0);
  }
  return c;
}

}  // namespace hil::emu
