#include "hilctl/stiffness_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hil/robot/robot_description.h"
#include "hil/util/yaml_reader.h"
#include "hilctl/controller_log.h"

namespace hil::client {
namespace {

constexpr double kG = 9.80665;

struct Test {
  int joint = 0;  // 1-based
  std::vector<double> posture;
  int link = 0;  // 1-based: where the load and the probe are
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  // of the load, and the probe's axis
};

v3::Vector3 wire(const Eigen::Vector3d& v) {
  v3::Vector3 w;
  w.set_x(v.x());
  w.set_y(v.y());
  w.set_z(v.z());
  return w;
}

// Least-squares slope of a straight line (with its offset).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0.0, sy = 0.0, sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxy += x[i] * y[i], sxx += x[i] * x[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// How far the probed point moves along the probe's axis per radian of each joint, in the
// test's posture, by the nominal URDF (on the real arm: a ruler): d . (a_j x (p - o_j)).
// The gap over it is the joint's deflection (section 3.3: stall torque over deflection).
std::vector<double> geometricLevers(const RobotDescription& robot, const Test& t) {
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < robot.dof(); ++i) {
    const JointDescription& j = robot.joints[i];
    frame = frame * j.origin * Eigen::AngleAxisd(t.posture[i], j.axis);
    frames.push_back(frame);
  }
  const Eigen::Vector3d p = frames[static_cast<size_t>(t.link - 1)] * t.point;
  std::vector<double> levers;
  for (size_t i = 0; i < robot.dof(); ++i) {
    const Eigen::Vector3d axis = frames[i].linear() * robot.joints[i].axis;
    levers.push_back(t.direction.dot(axis.cross(p - frames[i].translation())));
  }
  return levers;
}

// The experiment file's staircase, probe and dither.
struct Staircase {
  double step_kg = 0.0;
  int steps = 0;
  double step_s = 0.0, settle_s = 0.0, average_s = 0.0;
  int repeats = 0;
  double range = 0.0, noise = 0.0;  // the probe's
  double dither_rad = 0.0, dither_hz = 0.0;
};

Staircase readStaircase(const YamlReader& exp) {
  Staircase c;
  c.step_kg = exp.number("load_step_kg", 0.01, 100.0);
  c.steps = static_cast<int>(exp.integer("steps", 1, 100));
  c.step_s = exp.number("step_s", 0.1, 60.0);
  c.settle_s = exp.number("settle_s", 0.1, 60.0);
  c.average_s = exp.number("average_s", 0.01, c.step_s);
  c.repeats = static_cast<int>(exp.integer("repeats", 1, 100));
  const YamlReader probe = exp.child("probe");
  probe.onlyKeys({"range_m", "noise_m"});
  c.range = probe.number("range_m", 1e-6, 0.1);
  c.noise = probe.number("noise_m", 0.0, 1e-3);
  const YamlReader dither = exp.child("dither");
  dither.onlyKeys({"amplitude_rad", "frequency_hz"});
  c.dither_rad = dither.number("amplitude_rad", 0.0, 0.01);
  c.dither_hz = dither.number("frequency_hz", 0.1, 50.0);
  if (std::abs(c.average_s * c.dither_hz - std::round(c.average_s * c.dither_hz)) > 1e-6 ||
      std::round(c.average_s * c.dither_hz) < 1.0) {
    exp.fail("average_s", "must span a whole number of dither periods");
  }
  return c;
}

std::vector<Test> readTests(const YamlReader& exp) {
  std::vector<Test> tests;
  for (const YamlReader& t : exp.list("tests")) {
    t.onlyKeys({"joint", "posture_rad", "link", "point_in_link_m", "direction"});
    Test s;
    s.joint = static_cast<int>(t.integer("joint", 1, kMaxJoints));
    const YAML::Node pn = t.node()["posture_rad"];
    if (!pn.IsSequence()) t.fail("posture_rad", "expected a list of joint angles");
    s.posture = t.numbers("posture_rad", pn.size(), -M_PI, M_PI);
    s.link = static_cast<int>(t.integer("link", 1, kMaxJoints));
    const auto p = t.numbers("point_in_link_m", 3, -3.0, 3.0);
    s.point = Eigen::Vector3d(p[0], p[1], p[2]);
    const auto d = t.numbers("direction", 3, -1.0, 1.0);
    s.direction = Eigen::Vector3d(d[0], d[1], d[2]);
    if (s.direction.norm() < 0.5) t.fail("direction", "must be a unit vector");
    s.direction.normalize();
    tests.push_back(s);
  }
  return tests;
}

// The controller holds its start pose for the whole staircase, dithering every joint
// so that the reducers' static friction averages out of the stall torques (without it
// a 1 kg step often leaves a stuck motor, and its torque command, where it was).
void writeDitherProgram(const std::string& program, const Staircase& c, int n) {
  const double periods = std::ceil((c.settle_s + c.steps * c.step_s + 0.1) * c.dither_hz);
  std::ofstream p(program);
  p << "program:\n  segments:\n    - {type: dwell, duration_s: " << periods / c.dither_hz
    << ", dither_hz: " << c.dither_hz << ", dither_rad: [";
  for (int j = 0; j < n; ++j) p << (j ? ", " : "") << c.dither_rad;
  p << "]}\n";
  if (!p) throw std::runtime_error("cannot write " + program);
}

// The probe against the test's point and the load staircase there, for repeat r.
void armProbeAndLoad(session::SessionClient& session, const Test& t, int r, const Staircase& c) {
  v3::SetProbeRequest pr;
  pr.set_enabled(true);
  pr.set_link(static_cast<uint32_t>(t.link));
  *pr.mutable_point_in_link_m() = wire(t.point);
  *pr.mutable_axis() = wire(t.direction);
  pr.set_range_m(c.range);
  pr.set_noise_m(c.noise);
  pr.set_noise_set(true);
  pr.set_seed(static_cast<uint64_t>(1000 * t.joint + r));
  session.setProbe(pr);
  v3::WrenchProfile w;
  w.set_shape(v3::WrenchProfile::SHAPE_STEPS);
  *w.mutable_force_n() = wire(t.direction * c.step_kg * kG);
  w.set_step_count(static_cast<uint32_t>(c.steps));
  w.set_step_duration_s(c.step_s);
  w.set_start_time_ns(std::llround(c.settle_s * 1e9));
  w.set_link(static_cast<uint32_t>(t.link));
  *w.mutable_point_in_link_m() = wire(t.point);
  session.setWrench(w);
}

// Steady state at the end of each level: mean torque commands and probe gap.
struct LevelMeans {
  std::vector<std::array<double, kMaxJoints>> tau;
  std::vector<double> gap;
};

LevelMeans levelMeans(const ControllerLog& log, const std::string& stem, const Staircase& c,
                      int n) {
  const std::vector<double>& gaps = log.scalar("probe");  // the scenario's probe
  LevelMeans lm;
  lm.tau.resize(static_cast<size_t>(c.steps) + 1);
  lm.gap.resize(static_cast<size_t>(c.steps) + 1);
  for (int m = 0; m <= c.steps; ++m) {
    const double end = c.settle_s + m * c.step_s;
    const auto t0 = std::llround((end - c.average_s) * 1e9), t1 = std::llround(end * 1e9);
    std::array<double, kMaxJoints> sum{};
    double gsum = 0.0;
    int count = 0;
    for (size_t k = 0; k < log.time_ns.size(); ++k) {
      if (log.time_ns[k] < t0 || log.time_ns[k] >= t1) continue;
      if (std::isnan(gaps[k])) {
        throw std::runtime_error(stem + ".csv: the probe is out of its range at " +
                                 std::to_string(m * c.step_kg) + " kg");
      }
      for (int j = 0; j < n; ++j)
        sum[static_cast<size_t>(j)] += log.torque_command[k][static_cast<size_t>(j)];
      gsum += gaps[k];
      ++count;
    }
    if (count == 0)
      throw std::runtime_error(stem + ".csv: no samples at load level " + std::to_string(m));
    for (int j = 0; j < n; ++j)
      lm.tau[static_cast<size_t>(m)][static_cast<size_t>(j)] = sum[static_cast<size_t>(j)] / count;
    lm.gap[static_cast<size_t>(m)] = gsum / count;
  }
  return lm;
}

// One repeat's k of the tested joint from its level means.
double stiffnessOf(const LevelMeans& lm, const Test& t, const Staircase& c,
                   const std::vector<double>& geometric, const std::map<int, double>& identified,
                   const std::string& stem) {
  // The geometric lever with the sign the stall torque's slope gives it (the torque
  // command holds the load: its sign convention is the drive's).
  auto leverOf = [&](int joint, double torque_slope) {
    return std::copysign(std::abs(geometric[static_cast<size_t>(joint - 1)]), torque_slope);
  };
  // Slopes over the loaded levels (1 to 5 kg): the increments between them. The
  // unloaded level is left out: there the reducer's friction holds the motor from
  // the other side, an offset in the stall torque that the loaded levels share.
  std::vector<double> force;
  for (int m = 1; m <= c.steps; ++m) force.push_back(m * c.step_kg * kG);
  auto torqueOf = [&](int joint) {
    std::vector<double> y;
    for (int m = 1; m <= c.steps; ++m) {
      y.push_back(lm.tau[static_cast<size_t>(m)][static_cast<size_t>(joint - 1)]);
    }
    return y;
  };
  // The gap, less what the joints identified before add: lever_j tau_j / k_j.
  std::vector<double> corrected(lm.gap.begin() + 1, lm.gap.end());
  for (const auto& [j, k] : identified) {
    if (j == t.joint) continue;
    const std::vector<double> tj = torqueOf(j);
    const double lever_j = leverOf(j, slope(force, tj));
    for (size_t m = 0; m < corrected.size(); ++m) corrected[m] -= lever_j * tj[m] / k;
  }
  // k = d tau / d theta, theta = gap / lever: the stall torque's slope enters once (it
  // carries what friction the dither leaves, a few per cent on the wrist's 1 N m steps).
  const double torque_slope = slope(force, torqueOf(t.joint));  // m
  const double compliance = slope(force, corrected);            // m/N
  if (!(compliance > 0.0)) {
    throw std::runtime_error(stem + ": the probe saw no deflection under the load");
  }
  return torque_slope * leverOf(t.joint, torque_slope) / compliance;
}

// The test's repeats: k of each, then their mean and spread.
JointStiffness testJoint(ExperimentSession& run, const YamlReader& exp, const Test& t,
                         const Staircase& c, const RobotDescription& robot, const TruthPage& truth,
                         const std::string& program, const std::map<int, double>& identified,
                         int n) {
  JointStiffness js;
  js.joint = t.joint;
  js.as_built = truth.joint_stiffness_nm_per_rad[static_cast<size_t>(t.joint - 1)];
  const std::vector<double> geometric = geometricLevers(robot, t);
  const std::string out_dir = run.outDir();
  for (int r = 0; r < c.repeats; ++r) {
    run.session().setPayload(0.0);
    run.session().reset(t.posture);
    armProbeAndLoad(run.session(), t, r, c);
    const std::string stem =
        out_dir + "/joint" + std::to_string(t.joint) + "-repeat" + std::to_string(r + 1);
    run.runController(stem, {"--config", exp.path("controller"), "--program", program, "--log",
                             stem + ".csv", "--name", "hilctl-stiffness"});
    const ControllerLog log = readControllerLog(stem + ".csv");
    js.repeats.push_back(
        stiffnessOf(levelMeans(log, stem, c, n), t, c, geometric, identified, stem));
  }
  js.lever_m = std::abs(geometric[static_cast<size_t>(t.joint - 1)]);
  double sum = 0.0, sum2 = 0.0;
  for (double k : js.repeats) sum += k, sum2 += k * k;
  js.mean = sum / c.repeats;
  js.std = std::sqrt(std::max(0.0, sum2 / c.repeats - js.mean * js.mean));
  return js;
}

// The identified figures, in joint order, for the controllers' configs.
void writeIdentified(const std::string& path, const std::string& experiment_file,
                     const Staircase& c, const std::map<int, double>& identified, int n) {
  std::ofstream out(path);
  out << "# Identified by `hilctl experiment stiffness` (" << experiment_file << "),\n# "
      << c.repeats << " repeats of loads " << c.step_kg << "-" << c.steps * c.step_kg
      << " kg; a joint not tested is null (a controller keeps its config's figure for it).\n";
  out << "identified_by: hilctl experiment stiffness\nstiffness_nm_per_rad: [";
  for (int j = 1; j <= n; ++j) {
    out << (j > 1 ? ", " : "");
    if (identified.count(j)) {
      out << std::llround(identified.at(j));
    } else {
      out << "null";
    }
  }
  out << "]\n";
}

}  // namespace

StiffnessResult runStiffnessExperiment(const ExperimentOptions& opt) {
  const YamlReader exp = YamlReader::load(opt.experiment_file);
  exp.onlyKeys({"description", "emulator_config", "controller", "load_step_kg", "steps", "step_s",
                "settle_s", "average_s", "repeats", "probe", "tests", "dither"});
  const Staircase c = readStaircase(exp);
  const std::vector<Test> tests = readTests(exp);

  const RobotDescription robot =
      loadRobotDescription(YamlReader::load(exp.path("controller")).path("robot_urdf"));
  ExperimentSession run(opt, exp.path("emulator_config"));
  StiffnessResult result;
  result.out_dir = run.outDir();
  result.repeats = c.repeats;
  for (int m = 1; m <= c.steps; ++m) result.loads_kg.push_back(m * c.step_kg);
  const TruthPage truth = run.session().groundTruth(false, 0, 1);
  const int n = static_cast<int>(truth.joint_stiffness_nm_per_rad.size());
  const std::string program = result.out_dir + "/stiffness-program.yaml";
  writeDitherProgram(program, c, n);

  if (robot.dof() != static_cast<size_t>(n)) {
    throw std::runtime_error(opt.experiment_file + ": the controller's URDF has " +
                             std::to_string(robot.dof()) + " joints, the arm " + std::to_string(n));
  }
  std::map<int, double> identified;  // joint -> mean k, as the tests go
  for (const Test& t : tests) {
    if (static_cast<int>(t.posture.size()) != n || t.joint > n || t.link > n) {
      throw std::runtime_error(opt.experiment_file + ": test of joint " + std::to_string(t.joint) +
                               " does not fit the " + std::to_string(n) + "-joint arm");
    }
    const JointStiffness js = testJoint(run, exp, t, c, robot, truth, program, identified, n);
    identified[t.joint] = js.mean;
    result.joints.push_back(js);
    if (!opt.quiet) {
      std::fprintf(stderr, "hilctl: joint %d: k = %.0f N m/rad (as built %.0f)\n", t.joint, js.mean,
                   js.as_built);
    }
  }
  run.session().reset();
  result.written = result.out_dir + "/identified-stiffness.yaml";
  writeIdentified(result.written, opt.experiment_file, c, identified, n);
  return result;
}

std::string formatStiffnessTable(const StiffnessResult& r) {
  std::ostringstream s;
  char line[200];
  s << "Joint stiffness (section 3.3): " << r.repeats << " repeats, loads " << r.loads_kg.front()
    << "-" << r.loads_kg.back() << " kg\n";
  std::snprintf(line, sizeof line, "%6s %10s %16s %10s %16s %9s\n", "joint", "lever (m)",
                "identified k", "std", "as built k", "error");
  s << line;
  for (const JointStiffness& j : r.joints) {
    std::snprintf(line, sizeof line, "%6d %10.3f %16.1f %10.2f %16.1f %8.2f%%\n", j.joint,
                  j.lever_m, j.mean, j.std, j.as_built, 100.0 * (j.mean - j.as_built) / j.as_built);
    s << line;
  }
  s << "(N m/rad) written: " << r.written << "\nlogs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatStiffnessJson(const StiffnessResult& r) {
  nlohmann::json j;
  j["joints"] = nlohmann::json::array();
  for (const JointStiffness& js : r.joints) {
    j["joints"].push_back({{"joint", js.joint},
                           {"identified_nm_per_rad", js.mean},
                           {"std_nm_per_rad", js.std},
                           {"repeats_nm_per_rad", js.repeats},
                           {"lever_m", js.lever_m},
                           {"as_built_nm_per_rad", js.as_built},
                           {"error_rel", (js.mean - js.as_built) / js.as_built}});
  }
  j["loads_kg"] = r.loads_kg;
  j["written"] = r.written;
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
