#include "hilctl/circle_experiment.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hil/util/yaml_reader.h"
#include "hilctl/controller_log.h"
#include "hilctl/experiment_session.h"
#include "hilctl/tracker_calibration_run.h"
#include "hilctl/tracker_frame_fit.h"

namespace hil::client {
namespace {

struct CaseSpec {
  std::string controller;
  double payload_kg;
};

struct Window {
  int64_t t_start_ns, t_end_ns;
  Circle circle;
};

Window readContourWindow(const std::string& summary_path) {
  const SummaryWindow w = findWindow(readSummaryWindows(summary_path), "contour", summary_path);
  if (w.type != "circle") throw std::runtime_error("the 'contour' segment must be a circle");
  return {w.t_start_ns, w.t_end_ns, Circle{w.center, w.radius}};
}

// One evaluated point of the path: where, and how far from the circle.
struct ContourPoint {
  int64_t time_ns;
  Eigen::Vector3d p;  // robot frame, m
  double error_mm;
};

void writeContour(const std::string& path, const std::vector<ContourPoint>& pts) {
  std::ofstream out(path);
  out << "time_s,x_mm,y_mm,z_mm,contour_error_mm\n";
  out.precision(9);
  for (const ContourPoint& c : pts) {
    out << static_cast<double>(c.time_ns) * 1e-9 << ',' << c.p.x() * 1e3 << ',' << c.p.y() * 1e3
        << ',' << c.p.z() * 1e3 << ',' << c.error_mm << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

ErrorStats stats(const std::vector<ContourPoint>& pts) {
  std::vector<double> e;
  for (const ContourPoint& c : pts) e.push_back(c.error_mm);
  return statistics(e);
}

std::vector<ContourPoint> truthContour(const std::vector<TruthPoint>& truth, const Window& w) {
  std::vector<ContourPoint> out;
  for (const TruthPoint& p : truth) {
    if (p.time_ns < w.t_start_ns || p.time_ns > w.t_end_ns) continue;
    out.push_back({p.time_ns, p.flange, distanceToCircle(w.circle, p.flange) * 1e3});
  }
  if (out.empty()) throw std::runtime_error("no ground truth inside the contour window");
  return out;
}

// The paper's measurement (section 4.2): T1 gives the flange in the base-station frame;
// the target circle is taken into the worktable frame through the calibrated HTMs, and
// so is the flange. The tracker's 0.1 mm noise would add about 0.14 mm in quadrature to
// every figure; a centred average over 5 samples (20 ms, 1 mm of path at 50 mm/s, where
// the circle's sagitta is 1 um) brings that below 0.07 mm without lag.
constexpr int kTrackerAverage = 5;

std::vector<ContourPoint> trackerContour(const ControllerLog& log, const Window& w,
                                         const TrackerCalibration& cal,
                                         const std::string& flange_tracker,
                                         const Eigen::Vector3d& t1_in_flange) {
  std::vector<int64_t> times;
  std::vector<Eigen::Vector3d> station;
  for (const TrackerPoint& p : log.pose(flange_tracker)) {
    if (p.time_ns < w.t_start_ns || p.time_ns > w.t_end_ns) continue;
    times.push_back(p.time_ns);
    station.push_back(flangeInStation(p, t1_in_flange));
  }
  if (station.empty()) throw std::runtime_error("no tracker samples inside the contour window");
  station = centredAverage(station, kTrackerAverage);
  const Eigen::Isometry3d table_from_station = cal.worktable_in_station.inverse();
  const Eigen::Isometry3d table_from_robot = table_from_station * cal.robot_in_station;
  const Circle c{table_from_robot * w.circle.center, w.circle.radius,
                 table_from_robot.linear() * w.circle.normal};
  const Eigen::Isometry3d robot_from_station = cal.robot_in_station.inverse();
  std::vector<ContourPoint> out;
  for (size_t i = 0; i < station.size(); ++i) {
    out.push_back({times[i], robot_from_station * station[i],
                   distanceToCircle(c, table_from_station * station[i]) * 1e3});
  }
  return out;
}

// The paper's row of `c`, or null.
const PaperRow* paperRowOf(const ExperimentResult& r, const CaseResult& c) {
  for (const PaperRow& p : r.paper) {
    if (p.controller == c.controller && std::abs(p.payload_kg - c.payload_kg) < 1e-9) return &p;
  }
  return nullptr;
}

// What the paper measured is what is compared with it: the calibrated tracker's figures
// when there are some, else ground truth.
const ErrorStats& measuredLikeThePaper(const CaseResult& c) {
  return c.tracker_mm.samples > 0 ? c.tracker_mm : c.contour_mm;
}

// "peak 2.717 mm against 1.08 +- 0.27" for each figure beyond its stated tolerance, then
// the row's reason; empty when every figure is within.
std::string remarkOf(const CaseResult& c, const PaperRow& p) {
  const ErrorStats& m = measuredLikeThePaper(c);
  std::string beyond;
  char buf[96];
  const auto check = [&](const char* name, double got, double paper, double tol) {
    if (tol <= 0.0 || std::abs(got - paper) <= tol) return;
    std::snprintf(buf, sizeof buf, "%s%s %.3f mm against the paper's %.2f +- %.2f",
                  beyond.empty() ? "" : ", ", name, got, paper, tol);
    beyond += buf;
  };
  check("peak", m.peak, p.stats.peak, p.tolerance.peak);
  check("RMS", m.rms, p.stats.rms, p.tolerance.rms);
  check("STD", m.std, p.stats.std, p.tolerance.std);
  if (beyond.empty()) return {};
  return beyond + ": " + (p.remark.empty() ? "no reason given in the experiment file" : p.remark);
}

void addRemarks(ExperimentResult& r) {
  for (CaseResult& c : r.cases) {
    if (const PaperRow* p = paperRowOf(r, c)) c.remark = remarkOf(c, *p);
  }
}

std::map<std::string, std::string> readControllers(const YamlReader& exp) {
  std::map<std::string, std::string> controllers;
  const YamlReader ctl = exp.child("controllers");
  for (const auto& kv : ctl.node()) {
    const std::string name = kv.first.as<std::string>();
    controllers[name] = ctl.path(name);
  }
  return controllers;
}

std::vector<CaseSpec> readCases(const YamlReader& exp,
                                const std::map<std::string, std::string>& controllers) {
  std::vector<CaseSpec> cases;
  for (const YamlReader& c : exp.list("cases")) {
    c.onlyKeys({"controller", "payload_kg"});
    CaseSpec s{c.text("controller"), c.number("payload_kg", 0.0, 50.0)};
    if (!controllers.count(s.controller)) c.fail("controller", "not listed under 'controllers'");
    cases.push_back(s);
  }
  return cases;
}

std::vector<PaperRow> readPaperRows(const YamlReader& exp) {
  std::vector<PaperRow> rows;
  if (!exp.has("paper")) return rows;
  for (const YamlReader& p : exp.list("paper")) {
    p.onlyKeys({"controller", "payload_kg", "peak", "rms", "std", "tolerance", "remark"});
    PaperRow row;
    row.controller = p.text("controller");
    row.payload_kg = p.number("payload_kg", 0.0, 50.0);
    row.stats.peak = p.number("peak", 0.0, 1e3);
    row.stats.rms = p.number("rms", 0.0, 1e3);
    row.stats.std = p.number("std", 0.0, 1e3);
    if (p.has("tolerance")) {
      const YamlReader t = p.child("tolerance");
      t.onlyKeys({"peak", "rms", "std"});
      row.tolerance = {t.number("peak", 0.0, 1e3, 0.0), t.number("rms", 0.0, 1e3, 0.0),
                       t.number("std", 0.0, 1e3, 0.0), 0};
    }
    row.remark = p.text("remark", "");
    rows.push_back(row);
  }
  return rows;
}

// The tracker's calibration, when the experiment has one: its spec and what it found.
struct TrackerCalibrationRun {
  CalibrationSpec spec;
  CalibrationResult cal;
};

// With the tracker: its HTMs first, from the calibration moves on this same emulator.
std::optional<TrackerCalibrationRun> calibrateIfAsked(const YamlReader& exp, ExperimentSession& run,
                                                      ExperimentResult& result, bool quiet) {
  if (!exp.has("tracker_calibration")) return std::nullopt;
  TrackerCalibrationRun t;
  t.spec = loadCalibrationSpec(exp.path("tracker_calibration"));
  t.cal = calibrateTracker(run, t.spec, result.out_dir + "/tracker-calibration");
  result.calibration_rest_error_mm = t.cal.rest_error_rms_mm;
  result.calibration_arm_error_mm = t.cal.arm_error_rms_mm;
  if (!quiet) {
    std::fprintf(stderr,
                 "hilctl: tracker calibrated (%.3f mm RMS at rest against truth; the arm "
                 "%.3f mm from its commanded rests)\n",
                 t.cal.rest_error_rms_mm, t.cal.arm_error_rms_mm);
  }
  return t;
}

// Case `index` of `count`: the controller's run, its contour from ground truth and (with a
// calibration) from the tracker.
CaseResult runCase(ExperimentSession& run, const ExperimentOptions& opt, const CaseSpec& c,
                   int index, int count, const std::string& controller_config,
                   const std::optional<TrackerCalibrationRun>& cal, const std::string& out_dir) {
  const std::string stem = out_dir + "/case" + std::to_string(index) + "-" + c.controller;
  run.session().setPayload(c.payload_kg);
  run.session().reset();
  std::vector<std::string> args{
      "--config",  controller_config, "--program", opt.experiment_file,     "--log", stem + ".csv",
      "--summary", stem + ".json",    "--name",    "hilctl-" + c.controller};
  if (cal) addCalibrationArgs(args, cal->cal.file);
  run.setCase({index, count, c.controller});
  const std::vector<TruthPoint> truth = run.runController(stem, args);
  const Window w = readContourWindow(stem + ".json");
  const std::vector<ContourPoint> from_truth = truthContour(truth, w);
  writeContour(stem + "-contour.csv", from_truth);
  CaseResult cr{c.controller, c.payload_kg, stats(from_truth), {}, stem, {}};
  if (cal) {
    const std::vector<ContourPoint> from_tracker =
        trackerContour(readControllerLog(stem + ".csv"), w, cal->cal.calibration,
                       cal->spec.flange_tracker, cal->spec.t1_in_flange);
    writeContour(stem + "-tracker-contour.csv", from_tracker);
    cr.tracker_mm = stats(from_tracker);
  }
  return cr;
}

// The table's head and a row per case: measured like the paper, the paper's, ground truth.
void formatCaseRows(std::ostringstream& s, const ExperimentResult& r, bool tracker) {
  char line[400];
  s << "Circle r = 100 mm in the xy plane: contour error (mm), "
    << (tracker ? "measured as the paper did (the calibrated tracker), beside the paper's; "
                  "ground truth, which also holds the arm's absolute error, apart\n"
                : "from ground truth (no tracker calibration in this experiment)\n");
  std::snprintf(line, sizeof line, "%-14s %8s %s %-22s | %s\n", "controller", "payload",
                tracker ? "tracker: peak     RMS     STD" : "truth:   peak     RMS     STD",
                "paper peak / RMS / STD",
                tracker ? "truth, with the arm's error: peak  RMS  STD" : "");
  s << line;
  for (const CaseResult& c : r.cases) {
    std::string paper = "-";
    if (const PaperRow* p = paperRowOf(r, c)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f / %.2f / %.2f", p->stats.peak, p->stats.rms,
                    p->stats.std);
      paper = buf;
    }
    const ErrorStats& m = measuredLikeThePaper(c);
    char truth[64] = "";
    if (tracker) {
      std::snprintf(truth, sizeof truth, "%6.3f %7.3f %7.3f", c.contour_mm.peak, c.contour_mm.rms,
                    c.contour_mm.std);
    }
    std::snprintf(line, sizeof line, "%-14s %5.1f kg %14.3f %7.3f %7.3f %-22s | %s\n",
                  c.controller.c_str(), c.payload_kg, m.peak, m.rms, m.std, paper.c_str(), truth);
    s << line;
  }
}

// RMS increase under payload, per controller, against its own unloaded case.
void formatPayloadIncreases(std::ostringstream& s, const ExperimentResult& r, bool tracker) {
  char line[400];
  for (const CaseResult& loaded : r.cases) {
    if (loaded.payload_kg == 0.0) continue;
    for (const CaseResult& base : r.cases) {
      if (base.controller != loaded.controller || base.payload_kg != 0.0) continue;
      // As the paper measured it (the tracker) where there is one, and from ground truth.
      const double truth = loaded.contour_mm.rms - base.contour_mm.rms;
      if (tracker) {
        std::snprintf(line, sizeof line,
                      "RMS increase with %.1f kg, %s: %.3f mm by the tracker (ground truth %.3f)",
                      loaded.payload_kg, loaded.controller.c_str(),
                      loaded.tracker_mm.rms - base.tracker_mm.rms, truth);
      } else {
        std::snprintf(line, sizeof line, "RMS increase with %.1f kg, %s: %.3f mm",
                      loaded.payload_kg, loaded.controller.c_str(), truth);
      }
      s << line;
      for (const PaperRow& pl : r.paper) {
        if (pl.controller != loaded.controller || pl.payload_kg != loaded.payload_kg) continue;
        // The paper's unloaded figure is 0.59 mm for both controllers (its Table 1 note).
        for (const PaperRow& pb : r.paper) {
          if (pb.payload_kg != 0.0) continue;
          std::snprintf(line, sizeof line, " (paper %.2f mm)", pl.stats.rms - pb.stats.rms);
          s << line;
          break;
        }
      }
      s << "\n";
    }
  }
}

}  // namespace

ExperimentResult runCircleExperiment(const ExperimentOptions& opt) {
  const YamlReader exp = YamlReader::load(opt.experiment_file);
  exp.onlyKeys({"emulator_config", "controllers", "cases", "paper", "program", "description",
                "tracker_calibration"});
  const std::map<std::string, std::string> controllers = readControllers(exp);
  const std::vector<CaseSpec> cases = readCases(exp, controllers);
  ExperimentResult result;
  result.paper = readPaperRows(exp);

  ExperimentSession run(opt, exp.path("emulator_config"));
  result.out_dir = run.outDir();
  const std::optional<TrackerCalibrationRun> cal = calibrateIfAsked(exp, run, result, opt.quiet);
  int index = 0;
  for (const CaseSpec& c : cases) {
    ++index;
    result.cases.push_back(runCase(run, opt, c, index, static_cast<int>(cases.size()),
                                   controllers.at(c.controller), cal, result.out_dir));
    if (!opt.quiet) {
      std::fprintf(stderr, "hilctl: case %d (%s, %.1f kg): RMS %.3f mm over %zu samples\n", index,
                   c.controller.c_str(), c.payload_kg, result.cases.back().contour_mm.rms,
                   result.cases.back().contour_mm.samples);
    }
  }
  run.session().setPayload(0.0);
  addRemarks(result);
  return result;
}

std::string formatTable(const ExperimentResult& r) {
  std::ostringstream s;
  char line[400];
  const bool tracker = r.calibration_rest_error_mm >= 0.0;
  formatCaseRows(s, r, tracker);
  formatPayloadIncreases(s, r, tracker);
  if (tracker) {
    std::snprintf(line, sizeof line,
                  "tracker calibrated from T1-T4 (section 4.2): %.3f mm RMS from ground truth at "
                  "rest, where the arm itself is %.3f mm from its commanded position (its "
                  "as-built geometry: ground truth includes it, the calibrated tracker does "
                  "not see its rigid part)\n",
                  r.calibration_rest_error_mm, r.calibration_arm_error_mm);
    s << line;
  }
  for (const CaseResult& c : r.cases) {
    if (c.remark.empty()) continue;
    std::snprintf(line, sizeof line, "remark: %s %.1f kg: ", c.controller.c_str(), c.payload_kg);
    s << line << c.remark << "\n";
  }
  s << "logs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatJson(const ExperimentResult& r) {
  auto stats = [](const ErrorStats& e) {
    return nlohmann::json{{"peak", e.peak}, {"rms", e.rms}, {"std", e.std}, {"samples", e.samples}};
  };
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const CaseResult& c : r.cases) {
    nlohmann::json cj{{"controller", c.controller},
                      {"payload_kg", c.payload_kg},
                      {"contour_error_mm", stats(c.contour_mm)},
                      {"files", c.stem}};
    if (c.tracker_mm.samples > 0) cj["tracker_contour_error_mm"] = stats(c.tracker_mm);
    if (!c.remark.empty()) cj["remark"] = c.remark;
    j["cases"].push_back(cj);
  }
  j["paper"] = nlohmann::json::array();
  for (const PaperRow& p : r.paper) {
    j["paper"].push_back({{"controller", p.controller},
                          {"payload_kg", p.payload_kg},
                          {"contour_error_mm", stats(p.stats)}});
  }
  if (r.calibration_rest_error_mm >= 0.0)
    j["calibration_rest_error_mm"] = r.calibration_rest_error_mm;
  if (r.calibration_arm_error_mm >= 0.0) j["calibration_arm_error_mm"] = r.calibration_arm_error_mm;
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
