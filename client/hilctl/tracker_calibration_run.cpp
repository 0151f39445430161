#include "hilctl/tracker_calibration_run.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hil/util/yaml_reader.h"
#include "hilctl/controller_log.h"
#include "hilctl/tracker_frame_fit.h"

namespace hil::client {
namespace {

// Samples of a window that lie in its last `keep` fraction (the arm has settled there).
template <class F>
void forTail(const SummaryWindow& w, double keep, F&& f, int64_t t) {
  const auto start =
      w.t_end_ns - static_cast<int64_t>(keep * static_cast<double>(w.t_end_ns - w.t_start_ns));
  if (t >= start && t <= w.t_end_ns) f();
}

// Worktable: the mean of each fixed tracker over the whole run.
std::array<Eigen::Vector3d, 3> worktableMeans(const ControllerLog& log,
                                              const CalibrationSpec& spec) {
  std::array<Eigen::Vector3d, 3> table{};
  for (size_t i = 0; i < table.size(); ++i) {
    const std::vector<TrackerPoint>& samples = log.pose(spec.worktable_trackers[i]);
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const TrackerPoint& p : samples) s += p.position;
    table[i] = s / static_cast<double>(samples.size());
  }
  return table;
}

// The directions the flange moved along in the windows "x", "y" and "z".
std::array<Eigen::Vector3d, 3> axisDirections(const std::vector<TrackerPoint>& t1,
                                              const std::vector<SummaryWindow>& windows,
                                              const CalibrationSpec& spec) {
  std::array<Eigen::Vector3d, 3> axes;
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const SummaryWindow w = findWindow(windows, names[a], spec.file);
    std::vector<Eigen::Vector3d> pts;
    for (const TrackerPoint& p : t1) {
      if (p.time_ns >= w.t_start_ns && p.time_ns <= w.t_end_ns)
        pts.push_back(flangeInStation(p, spec.t1_in_flange));
    }
    axes[static_cast<size_t>(a)] = lineDirection(pts);
  }
  return axes;
}

// Rest points: the settled second half of every window tagged "rest", and ground truth
// there (evaluation only).
struct Rests {
  std::vector<RestPoint> points;
  std::vector<std::pair<const SummaryWindow*, Eigen::Vector3d>> truth;
};

Rests restPoints(const std::vector<SummaryWindow>& windows, const std::vector<TrackerPoint>& t1,
                 const ControllerLog& log, const std::vector<TruthPoint>& truth,
                 const CalibrationSpec& spec) {
  Rests r;
  for (const SummaryWindow& w : windows) {
    if (w.tag != "rest") continue;
    RestPoint rp{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    int ns = 0, nr = 0;
    for (const TrackerPoint& p : t1) {
      forTail(
          w, 0.5, [&] { rp.station += flangeInStation(p, spec.t1_in_flange), ++ns; }, p.time_ns);
    }
    for (size_t k = 0; k < log.time_ns.size(); ++k) {
      forTail(
          w, 0.5, [&] { rp.robot += log.cartesian_ref[k], ++nr; }, log.time_ns[k]);
    }
    if (ns == 0 || nr == 0) throw std::runtime_error(spec.file + ": a rest window has no samples");
    rp.station /= ns;
    rp.robot /= nr;
    r.points.push_back(rp);
    Eigen::Vector3d tr = Eigen::Vector3d::Zero();
    int nt = 0;
    for (const TruthPoint& p : truth)
      forTail(
          w, 0.5, [&] { tr += p.flange, ++nt; }, p.time_ns);
    r.truth.emplace_back(&w, nt ? Eigen::Vector3d(tr / nt) : Eigen::Vector3d::Constant(NAN));
  }
  return r;
}

// The largest |angle - 90 deg| between the fitted axes.
double nonorthogonalityDeg(const std::array<Eigen::Vector3d, 3>& axes) {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double deg =
          std::acos(std::clamp(axes[static_cast<size_t>(i)].dot(axes[static_cast<size_t>(j)]), -1.0,
                               1.0)) *
          180.0 / M_PI;
      worst = std::max(worst, std::abs(deg - 90));
    }
  }
  return worst;
}

// The calibrated tracker, and the arm's commanded rests, against ground truth at rest.
void restErrors(const Rests& rests, CalibrationResult& out) {
  double sum2 = 0.0, arm2 = 0.0;
  for (size_t i = 0; i < rests.points.size(); ++i) {
    const Eigen::Vector3d mapped =
        out.calibration.robot_in_station.inverse() * rests.points[i].station;
    sum2 += (mapped - rests.truth[i].second).squaredNorm();
    arm2 += (rests.points[i].robot - rests.truth[i].second).squaredNorm();
  }
  const double count = static_cast<double>(rests.points.size());
  out.rest_error_rms_mm = std::sqrt(sum2 / count) * 1e3;
  out.arm_error_rms_mm = std::sqrt(arm2 / count) * 1e3;
}

}  // namespace

CalibrationSpec loadCalibrationSpec(const std::string& path) {
  const YamlReader r = YamlReader::load(path);
  r.onlyKeys({"description", "emulator_config", "controller", "t1_in_flange_m", "flange_tracker",
              "worktable_trackers", "program"});
  CalibrationSpec s;
  s.file = path;
  s.emulator_config = r.path("emulator_config");
  s.controller = r.path("controller");
  const auto o = r.numbers("t1_in_flange_m", 3, -1.0, 1.0);
  s.t1_in_flange = Eigen::Vector3d(o[0], o[1], o[2]);
  s.flange_tracker = r.text("flange_tracker", s.flange_tracker);
  if (r.has("worktable_trackers")) {
    const auto names = r.list("worktable_trackers");
    if (names.size() != 3) r.fail("worktable_trackers", "names 3 trackers: origin, x axis, plane");
    for (size_t i = 0; i < 3; ++i) s.worktable_trackers[i] = names[i].node().as<std::string>();
  }
  return s;
}

CalibrationResult calibrateTracker(ExperimentSession& run, const CalibrationSpec& spec,
                                   const std::string& stem) {
  run.session().setPayload(0.0);
  run.session().reset();
  const std::vector<TruthPoint> truth = run.runController(
      stem, {"--config", spec.controller, "--program", spec.file, "--log", stem + ".csv",
             "--summary", stem + ".json", "--name", "hilctl-calibrate"});
  const ControllerLog log = readControllerLog(stem + ".csv");
  const std::vector<SummaryWindow> windows = readSummaryWindows(stem + ".json");

  const std::array<Eigen::Vector3d, 3> table = worktableMeans(log, spec);
  const std::vector<TrackerPoint>& t1 = log.pose(spec.flange_tracker);
  const std::array<Eigen::Vector3d, 3> axes = axisDirections(t1, windows, spec);
  const Rests rests = restPoints(windows, t1, log, truth, spec);

  CalibrationResult out;
  out.calibration.worktable_in_station = worktableFrame(table[0], table[1], table[2]);
  out.calibration.robot_in_station = robotFrame(axes, rests.points);
  out.axes_nonorthogonality_deg = nonorthogonalityDeg(axes);
  restErrors(rests, out);
  out.file = stem + ".yaml";
  saveTrackerCalibration(out.file, out.calibration,
                         "written by hilctl experiment calibrate from " + spec.file);
  return out;
}

CalibrationResult runCalibrateExperiment(const ExperimentOptions& opt) {
  const CalibrationSpec spec = loadCalibrationSpec(opt.experiment_file);
  ExperimentSession run(opt, spec.emulator_config);
  return calibrateTracker(run, spec, run.outDir() + "/tracker-calibration");
}

std::string formatCalibration(const CalibrationResult& r) {
  std::ostringstream s;
  s.precision(6);
  auto pose = [&](const char* name, const Eigen::Isometry3d& p) {
    const Eigen::Vector3d t = p.translation();
    const Eigen::AngleAxisd aa(p.linear());
    s << name << ": origin (" << t.x() << ", " << t.y() << ", " << t.z() << ") m, rotation "
      << aa.angle() * 180.0 / M_PI << " deg about (" << aa.axis().x() << ", " << aa.axis().y()
      << ", " << aa.axis().z() << ")\n";
  };
  s << "Tracker calibration (base-station frame)\n";
  pose("robot", r.calibration.robot_in_station);
  pose("worktable", r.calibration.worktable_in_station);
  char line[400];
  std::snprintf(line, sizeof line,
                "fitted robot axes within %.4f deg of orthogonal; at the rest points the "
                "calibrated tracker is %.3f mm RMS from ground truth, the arm itself %.3f mm "
                "from where it was commanded (its geometric error, which a frame fitted to "
                "commanded positions inherits)\n",
                r.axes_nonorthogonality_deg, r.rest_error_rms_mm, r.arm_error_rms_mm);
  s << line << "written: " << r.file << "\n";
  return s.str();
}

void addCalibrationArgs(std::vector<std::string>& args, const std::string& file) {
  // Absolute (a --set path is found as the config's own are), single-quoted YAML.
  std::string quoted = "'";
  for (const char ch : std::filesystem::absolute(file).string()) {
    quoted += ch == '\'' ? std::string("''") : std::string(1, ch);
  }
  args.insert(args.end(), {"--set", "tracker.calibration=" + quoted + "'"});
}

std::string formatCalibrationJson(const CalibrationResult& r) {
  auto pose = [](const Eigen::Isometry3d& p) {
    nlohmann::json j;
    j["xyz_m"] = {p.translation().x(), p.translation().y(), p.translation().z()};
    std::vector<double> m;
    for (int i = 0; i < 9; ++i) m.push_back(p.linear()(i / 3, i % 3));
    j["rotation"] = m;
    return j;
  };
  nlohmann::json j;
  j["robot_in_station"] = pose(r.calibration.robot_in_station);
  j["worktable_in_station"] = pose(r.calibration.worktable_in_station);
  j["rest_error_rms_mm"] = r.rest_error_rms_mm;
  j["arm_error_rms_mm"] = r.arm_error_rms_mm;
  j["axes_nonorthogonality_deg"] = r.axes_nonorthogonality_deg;
  j["file"] = r.file;
  return j.dump();
}

}  // namespace hil::client
