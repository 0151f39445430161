#include "hil/emu/config/emulator_config.h"

#include <cmath>

#include "hil/emu/sensors/sensor_factory.h"
#include "hil/faults/fault_schedule_file.h"
#include "hil/robot/robot_description.h"
#include "hil/util/yaml_reader.h"
#include "hil/util/yaml_shapes.h"

namespace hil::emu {
namespace {

void readTiming(const YamlReader& timing, EmulatorConfig& c) {
  timing.onlyKeys({"mode", "control_period_s", "substeps", "integrator"});
  const std::string mode = timing.text("mode", "lockstep");
  if (mode == "lockstep") {
    c.timing_mode = TimingMode::kLockstep;
  } else if (mode == "realtime") {
    c.timing_mode = TimingMode::kRealtime;
  } else {
    timing.fail("mode", "must be 'lockstep' or 'realtime', not '" + mode + "'");
  }
  const double period = timing.number("control_period_s", 1e-4, 0.1, 1e-3);
  c.plant.period_ns = std::llround(period * 1e9);  // the control period: the plant's
  c.plant.substeps_per_period = static_cast<int>(timing.integer("substeps", 1, 1000, 10));
  c.plant.substep = period / c.plant.substeps_per_period;
  const std::string integrator = timing.text("integrator", "verlet");
  if (integrator == "euler") {
    c.plant.integrator = PlantModel::Integrator::kSemiImplicitEuler;
  } else if (integrator != "verlet") {
    timing.fail("integrator", "must be 'verlet' or 'euler', not '" + integrator + "'");
  }
}

void readWatchdog(const YamlReader& root, EmulatorConfig& c) {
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
}

ChannelLatency readLatency(const YamlReader& lat) {
  lat.onlyKeys({"command_periods", "command_jitter_periods", "feedback_periods",
                "feedback_jitter_periods", "seed"});
  ChannelLatency l;
  l.command_periods = static_cast<int>(lat.integer("command_periods", 0, 50, 0));
  l.command_jitter_periods = static_cast<int>(lat.integer("command_jitter_periods", 0, 50, 0));
  l.feedback_periods = static_cast<int>(lat.integer("feedback_periods", 0, 50, 0));
  l.feedback_jitter_periods = static_cast<int>(lat.integer("feedback_jitter_periods", 0, 50, 0));
  l.seed = static_cast<uint64_t>(lat.integer("seed", 0, INT64_MAX, 1));
  return l;
}

void readHome(const YamlReader& root, EmulatorConfig& c) {
  const size_t n = c.plant.robot.dof();
  const auto home = root.numbers("home_rad", n, -2.0 * M_PI, 2.0 * M_PI);
  for (size_t i = 0; i < n; ++i) {
    const auto& j = c.plant.robot.joints[i];
    if (home[i] < j.lower || home[i] > j.upper) {
      root.fail("home_rad[" + std::to_string(i) + "]", "outside the limits of " + j.name);
    }
    c.plant.home[i] = home[i];
  }
}

void readPayload(const YamlReader& p, PayloadGeometry& g) {
  p.onlyKeys({"com_in_flange_m", "radius_m", "length_m"});
  g.com_in_flange = readVector(p, "com_in_flange_m", 1.0);
  g.radius = p.number("radius_m", 0.0, 1.0, g.radius);
  g.length = p.number("length_m", 0.0, 2.0, g.length);
}

constexpr double kArcmin = M_PI / (180.0 * 60.0);

// The imperfections of one joint's reducer and motor (all off when absent).
DriveTrainErrors readDriveTrainErrors(const YamlReader& j, const JointDriveTrain& t) {
  DriveTrainErrors e;
  if (t.kind == JointDriveTrain::Kind::kRigid) {
    for (const char* key : {"backlash_arcmin", "output_friction_nm", "output_friction_band_rad_s",
                            "transmission_error_arcmin", "static_friction_nm",
                            "stribeck_speed_rad_s", "presliding_rad"})
      if (j.has(key)) j.fail(key, "is modelled for an elastic drive train only");
  } else {
    e.backlash = j.number("backlash_arcmin", 0.0, 600.0, 0.0) * kArcmin;
    e.output_friction = j.number("output_friction_nm", 0.0, 1e4, 0.0);
    e.output_friction_band = j.number("output_friction_band_rad_s", 1e-9, 10.0, 0.0);
    if (e.output_friction_band > 0.0 && e.output_friction <= 0.0)
      j.fail("output_friction_band_rad_s", "needs output_friction_nm > 0");
    if (j.has("static_friction_nm") != j.has("stribeck_speed_rad_s"))
      j.fail("static_friction_nm", "goes with stribeck_speed_rad_s (both or neither)");
    e.static_friction = j.number("static_friction_nm", t.coulomb_friction, 1e4, 0.0);
    e.stribeck_speed = j.number("stribeck_speed_rad_s", 1e-6, 100.0, 0.0);
    e.presliding = j.number("presliding_rad", 1e-9, 1e-2, 0.0);
    if (e.presliding > 0.0 && t.coulomb_friction <= 0.0)
      j.fail("presliding_rad", "needs coulomb_friction_nm > 0 (the level its bristles reach)");
    if (j.has("transmission_error_arcmin")) {
      // Once per output revolution and once per input (motor) revolution.
      const std::vector<double> a = j.numbers("transmission_error_arcmin", 2, 0.0, 60.0);
      e.transmission[0] = {a[0] * kArcmin, 1.0, 0.0};
      e.transmission[1] = {a[1] * kArcmin, t.gear_ratio, 0.0};
    }
  }
  e.cogging.amplitude = j.number("cogging_nm", 0.0, 1e3, 0.0);
  e.cogging.cycles = static_cast<double>(j.integer("cogging_cycles_per_rev", 1, 1000, 1));
  e.ripple.amplitude = j.number("torque_ripple_rel", 0.0, 0.5, 0.0);
  e.ripple.cycles = static_cast<double>(j.integer("torque_ripple_cycles_per_rev", 1, 1000, 1));
  return e;
}

// A joint's motor encoder: its resolution and, optionally, its disc's errors at the motor
// (interpolation error in the line period, eccentricity once per revolution).
EncoderParams readEncoder(const YamlReader& j) {
  EncoderParams e;
  e.counts_per_rev =
      static_cast<uint64_t>(j.integer("encoder_counts_per_rev", 4, int64_t{1} << 40));
  e.lines_per_rev = static_cast<uint64_t>(
      j.integer("encoder_lines_per_rev", 1, static_cast<int64_t>(e.counts_per_rev), 0));
  if (j.has("encoder_interpolation_rad")) {
    if (e.lines_per_rev == 0) {
      j.fail("encoder_interpolation_rad", "needs encoder_lines_per_rev (its period)");
    }
    const auto a = j.numbers("encoder_interpolation_rad", 2, 0.0, 1e-3);
    e.interpolation_rad[0] = a[0];
    e.interpolation_rad[1] = a[1];
  }
  e.eccentricity_rad = j.number("encoder_eccentricity_rad", 0.0, 1e-2, 0.0);
  return e;
}

// One joint's drive train, drive and encoder. `drive` holds the settings all drives share.
void readJoint(const YamlReader& j, const DriveParams& drive, double tau_c, EmulatorConfig& c) {
  j.onlyKeys({"drive_train",
              "gear_ratio",
              "rated_torque_nm",
              "rotor_inertia_kgm2",
              "stiffness_nm_per_rad",
              "spring_damping_nms_per_rad",
              "coulomb_friction_nm",
              "viscous_friction_nms_per_rad",
              "encoder_counts_per_rev",
              "encoder_lines_per_rev",
              "encoder_interpolation_rad",
              "encoder_eccentricity_rad",
              "brake",
              "end_stop_stiffness_nm_per_rad",
              "end_stop_damping_nms_per_rad",
              "backlash_arcmin",
              "output_friction_nm",
              "output_friction_band_rad_s",
              "static_friction_nm",
              "stribeck_speed_rad_s",
              "presliding_rad",
              "transmission_error_arcmin",
              "cogging_nm",
              "cogging_cycles_per_rev",
              "torque_ripple_rel",
              "torque_ripple_cycles_per_rev"});
  JointDriveTrain t;
  const std::string train = j.text("drive_train", "elastic");
  if (train != "elastic" && train != "rigid") {
    j.fail("drive_train", "must be elastic or rigid, not '" + train + "'");
  }
  t.kind = train == "rigid" ? JointDriveTrain::Kind::kRigid : JointDriveTrain::Kind::kElastic;
  t.gear_ratio = j.number("gear_ratio", 1.0, 10000.0);
  t.rotor_inertia = j.number("rotor_inertia_kgm2", 1e-9, 1.0);
  if (t.kind == JointDriveTrain::Kind::kElastic) {
    t.stiffness = j.number("stiffness_nm_per_rad", 1.0, 1e8);
    t.spring_damping = j.number("spring_damping_nms_per_rad", 0.0, 1e6, 0.0);
  } else if (j.has("stiffness_nm_per_rad") || j.has("spring_damping_nms_per_rad")) {
    j.fail("stiffness_nm_per_rad", "a rigid drive train has no spring (drive_train: elastic)");
  }
  t.coulomb_friction = j.number("coulomb_friction_nm", 0.0, 1e4, 0.0);
  t.viscous_friction = j.number("viscous_friction_nms_per_rad", 0.0, 1e4, 0.0);
  t.end_stop_stiffness = j.number("end_stop_stiffness_nm_per_rad", 0.0, 1e9, 0.0);
  t.end_stop_damping = j.number("end_stop_damping_nms_per_rad", 0.0, 1e7, 0.0);
  t.current_loop_time_constant = tau_c;
  t.brake = j.boolean("brake", true);
  t.errors = readDriveTrainErrors(j, t);
  c.plant.joints.push_back(t);
  DriveParams d = drive;
  d.rated_torque = j.number("rated_torque_nm", 1e-6, 1e4);
  c.drives.push_back(d);
  EncoderParams e = readEncoder(j);
  e.gear_ratio = t.gear_ratio;
  c.encoders.push_back(e);
}

// The drives' interface: analog volts (a DAC's resolution) or a digital torque in per
// mille of the rated torque (limited by the drive).
DriveParams readDrive(const YamlReader& drive) {
  DriveParams d;
  const std::string kind = drive.text("interface", "analog_voltage");
  if (kind == "analog_voltage") {
    drive.onlyKeys({"interface", "voltage_limit_v", "dac_bits", "current_loop_time_constant_s"});
    d.voltage_limit = drive.number("voltage_limit_v", 0.1, 100.0, 10.0);
    d.dac_bits = static_cast<int>(drive.integer("dac_bits", 0, 24, 16));
  } else if (kind == "digital_torque") {
    drive.onlyKeys({"interface", "max_torque_permille", "current_loop_time_constant_s"});
    d.interface = CommandInterface::kDigitalTorque;
    d.max_torque_permille =
        static_cast<int>(drive.integer("max_torque_permille", 1, kMaxTorquePermilleWord, 1000));
  } else {
    drive.fail("interface", "must be analog_voltage or digital_torque, not '" + kind + "'");
  }
  return d;
}

void readJoints(const YamlReader& root, EmulatorConfig& c) {
  const YamlReader drive = root.child("drive");
  const DriveParams d = readDrive(drive);
  c.command_interface = d.interface;
  const double tau_c = drive.number("current_loop_time_constant_s", 0.0, 0.1, 0.0);
  const auto joints = root.list("joints");
  const size_t n = c.plant.robot.dof();
  if (joints.size() != n) {
    root.fail("joints", "lists " + std::to_string(joints.size()) + " joints, the URDF has " +
                            std::to_string(n));
  }
  for (const YamlReader& j : joints) readJoint(j, d, tau_c, c);
}

AsBuiltSpread readAsBuilt(const YamlReader& a) {
  a.onlyKeys({"seed", "mass_rel", "com_m", "inertia_rel", "stiffness_rel", "friction_rel",
              "encoder_offset_rad", "drive_gain_rel", "drive_offset_v", "joint_origin_m",
              "joint_offset_rad", "axis_tilt_rad"});
  AsBuiltSpread s;
  s.seed = static_cast<uint64_t>(a.integer("seed", 0, INT64_MAX, 1));
  s.mass_rel = a.number("mass_rel", 0.0, 0.3, 0.0);
  s.com_m = a.number("com_m", 0.0, 0.05, 0.0);
  s.inertia_rel = a.number("inertia_rel", 0.0, 0.3, 0.0);
  s.stiffness_rel = a.number("stiffness_rel", 0.0, 0.3, 0.0);
  s.friction_rel = a.number("friction_rel", 0.0, 0.5, 0.0);
  s.encoder_offset_rad = a.number("encoder_offset_rad", 0.0, 1.0, 0.0);
  s.drive_gain_rel = a.number("drive_gain_rel", 0.0, 0.2, 0.0);
  s.drive_offset_v = a.number("drive_offset_v", 0.0, 0.5, 0.0);
  s.joint_origin_m = a.number("joint_origin_m", 0.0, 0.01, 0.0);
  s.joint_offset_rad = a.number("joint_offset_rad", 0.0, 0.05, 0.0);
  s.axis_tilt_rad = a.number("axis_tilt_rad", 0.0, 0.05, 0.0);
  return s;
}

}  // namespace

EmulatorConfig loadEmulatorConfig(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  root.onlyKeys({"robot", "timing", "gravity_mps2", "watchdog_periods", "watchdog_reaction",
                 "quick_stop_s", "latency", "faults", "command_range_v", "history_samples",
                 "home_rad", "payload", "joints", "drive", "sensors", "as_built",
                 "drive_train_errors"});
  EmulatorConfig c;
  c.file = path;
  const YamlReader robot = root.child("robot");
  robot.onlyKeys({"urdf"});
  c.plant.robot = loadRobotDescription(robot.path("urdf"));
  if (c.plant.robot.dof() > static_cast<size_t>(kMaxJoints)) {
    robot.fail("urdf", "more joints than the emulator supports");
  }
  readTiming(root.child("timing"), c);
  // Gravity in the robot base frame: how the robot is mounted (a planar arm moves in a
  // vertical plane, or lies flat with gravity along its joint axes).
  if (root.has("gravity_mps2")) c.plant.gravity = readVector(root, "gravity_mps2", 100.0);
  readWatchdog(root, c);
  if (root.has("latency")) c.latency = readLatency(root.child("latency"));
  if (root.has("faults")) c.faults = readFaultSchedule(root.child("faults"));
  c.command_range_v = root.number("command_range_v", 0.0, 1000.0, 12.0);
  c.history_samples = static_cast<size_t>(root.integer("history_samples", 16, 1 << 22, 65536));
  readHome(root, c);
  if (root.has("payload")) readPayload(root.child("payload"), c.plant.payload);
  readJoints(root, c);
  // `drive_train_errors: false`: the same unit with ideal reducers and motors (a model
  // like the one a paper simulates), its other settings kept.
  if (!root.boolean("drive_train_errors", true)) {
    for (JointDriveTrain& j : c.plant.joints) j.errors = {};
  }
  if (root.has("sensors")) {
    for (const YamlReader& s : root.list("sensors"))
      c.sensors.push_back(readSensor(s, c.plant.robot));
  }
  if (root.has("as_built")) c.as_built = readAsBuilt(root.child("as_built"));
  return c;
}

}  // namespace hil::emu
