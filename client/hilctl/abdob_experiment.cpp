#include "hilctl/abdob_experiment.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hil/util/yaml_reader.h"
#include "hilctl/controller_log.h"
#include "hilctl/path_samples.h"

namespace hil::client {
namespace {

struct Spec {
  std::map<std::string, std::string> planes;                              // plane: emulator
  std::map<std::string, std::map<std::string, std::string>> controllers;  // law: plane: file
  std::vector<std::pair<std::string, std::string>> cases;                 // law, plane
  std::vector<AbdobPaperRow> paper;
  std::string tag;
};

Spec readSpec(const std::string& file) {
  const YamlReader exp = YamlReader::load(file);
  exp.onlyKeys({"description", "planes", "controllers", "cases", "paper", "evaluate", "program"});
  Spec s;
  const YamlReader planes = exp.child("planes");
  for (const auto& kv : planes.node())
    s.planes[kv.first.as<std::string>()] = planes.path(kv.first.as<std::string>());
  const YamlReader ctl = exp.child("controllers");
  for (const auto& kv : ctl.node()) {
    const std::string law = kv.first.as<std::string>();
    const YamlReader per_plane = ctl.child(law);
    for (const auto& p : per_plane.node()) {
      const std::string plane = p.first.as<std::string>();
      if (!s.planes.count(plane)) per_plane.fail(plane, "not a plane listed under 'planes'");
      s.controllers[law][plane] = per_plane.path(plane);
    }
  }
  for (const YamlReader& c : exp.list("cases")) {
    c.onlyKeys({"controller", "plane"});
    const std::string law = c.text("controller"), plane = c.text("plane");
    if (!s.controllers.count(law)) c.fail("controller", "not listed under 'controllers'");
    if (!s.controllers[law].count(plane)) c.fail("plane", "no '" + law + "' config for it");
    s.cases.emplace_back(law, plane);
  }
  if (exp.has("paper")) {
    for (const YamlReader& p : exp.list("paper")) {
      p.onlyKeys({"controller", "rms_x", "rms_y", "tolerance_mm", "remark"});
      s.paper.push_back({p.text("controller"), p.number("rms_x", 0, 1e4), p.number("rms_y", 0, 1e4),
                         p.number("tolerance_mm", 0, 1e4, 0.0), p.text("remark", "")});
    }
  }
  s.tag = exp.text("evaluate", "path");
  return s;
}

// One cycle of the path: the reference, where the encoders put the hand, where it was.
struct PathPoint {
  int64_t time_ns;
  Eigen::Vector3d ref, encoders, truth;  // m
};

// Every cycle of the window's segment (the window leaves out the joint profiler's lag,
// which a Cartesian law's reference does not have), with the law's forward kinematics.
std::vector<PathPoint> pathPoints(const ControllerLog& log, const std::vector<TruthPoint>& truth,
                                  const SummaryWindow& w) {
  const std::vector<double>& x = log.lawSignal("x_fk", "m");
  const std::vector<double>& y = log.lawSignal("y_fk", "m");
  const std::vector<double>& z = log.lawSignal("z_fk", "m");
  std::vector<PathPoint> out;
  for (const PathSample& p : pathSamples(log, truth, w.segment)) {
    out.push_back({p.time_ns, p.ref, Eigen::Vector3d(x[p.row], y[p.row], z[p.row]), p.truth});
  }
  return out;
}

// The paper's x and y: the base's x and z.
AxisErrors errors(const std::vector<PathPoint>& pts, Eigen::Vector3d PathPoint::*measured) {
  std::vector<double> ex, ey;
  for (const PathPoint& p : pts) {
    ex.push_back(((p.*measured).x() - p.ref.x()) * 1e3);
    ey.push_back(((p.*measured).z() - p.ref.z()) * 1e3);
  }
  return {statistics(ex), statistics(ey)};
}

void writeErrors(const std::string& path, const std::vector<PathPoint>& pts,
                 const ControllerLog& log) {
  // The observer's estimates and the accelerometer's reading, where the law published them.
  const bool observer = log.hasLawSignal("d_hat1", "N m");
  std::ofstream out(path);
  out << "time_s,x_ref_mm,y_ref_mm,x_mm,y_mm,x_fk_mm,y_fk_mm,error_x_mm,error_y_mm"
      << (observer ? ",d_hat1_nm,d_hat2_nm,acc_x_mps2,acc_y_mps2" : "") << "\n";
  out.precision(9);
  size_t row = 0;
  for (const PathPoint& p : pts) {
    while (log.time_ns[row] != p.time_ns) ++row;
    out << static_cast<double>(p.time_ns) * 1e-9 << ',' << p.ref.x() * 1e3 << ',' << p.ref.z() * 1e3
        << ',' << p.truth.x() * 1e3 << ',' << p.truth.z() * 1e3 << ',' << p.encoders.x() * 1e3
        << ',' << p.encoders.z() * 1e3 << ',' << (p.encoders.x() - p.ref.x()) * 1e3 << ','
        << (p.encoders.z() - p.ref.z()) * 1e3;
    if (observer) {
      out << ',' << log.lawSignal("d_hat1", "N m")[row] << ','
          << log.lawSignal("d_hat2", "N m")[row] << ',' << log.lawSignal("acc_x", "m/s^2")[row]
          << ',' << log.lawSignal("acc_z", "m/s^2")[row];
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

AbdobResult runAbdobExperiment(const ExperimentOptions& opt) {
  const Spec spec = readSpec(opt.experiment_file);
  AbdobResult result;
  result.paper = spec.paper;
  if (spec.cases.empty()) throw std::runtime_error(opt.experiment_file + ": no cases");
  std::string plane = spec.cases.front().second;
  ExperimentSession run(opt, spec.planes.at(plane));
  result.out_dir = run.outDir();
  int index = 0;
  for (const auto& [law, case_plane] : spec.cases) {
    ++index;
    if (case_plane != plane) run.session().loadScenario(spec.planes.at(plane = case_plane));
    run.session().reset();
    const std::string stem =
        result.out_dir + "/case" + std::to_string(index) + "-" + law + "-" + plane;
    run.setCase({index, static_cast<int>(spec.cases.size()), law + " (" + plane + ")"});
    const std::vector<TruthPoint> truth = run.runController(
        stem, {"--config", spec.controllers.at(law).at(plane), "--program", opt.experiment_file,
               "--log", stem + ".csv", "--summary", stem + ".json", "--name", "hilctl-" + law});
    const ControllerLog log = readControllerLog(stem + ".csv");
    const SummaryWindow w =
        findWindow(readSummaryWindows(stem + ".json"), spec.tag, stem + ".json");
    const std::vector<PathPoint> pts = pathPoints(log, truth, w);
    writeErrors(stem + "-errors.csv", pts, log);
    result.cases.push_back(
        {law, plane, errors(pts, &PathPoint::encoders), errors(pts, &PathPoint::truth), stem, {}});
    if (!opt.quiet) {
      const AbdobCase& c = result.cases.back();
      std::fprintf(stderr, "hilctl: case %d (%s, %s plane): RMS x %.3f y %.3f mm (encoders)\n",
                   index, law.c_str(), plane.c_str(), c.encoders.x.rms, c.encoders.y.rms);
    }
  }
  for (AbdobCase& c : result.cases) {
    for (const AbdobPaperRow& p : result.paper) {
      if (p.controller != c.controller || p.tolerance_mm <= 0.0) continue;
      if (std::abs(c.encoders.x.rms - p.rms_x) <= p.tolerance_mm &&
          std::abs(c.encoders.y.rms - p.rms_y) <= p.tolerance_mm) {
        continue;
      }
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "RMS x / y %.3f / %.3f mm against the paper's %.3f / %.3f +- %.2f: ",
                    c.encoders.x.rms, c.encoders.y.rms, p.rms_x, p.rms_y, p.tolerance_mm);
      c.remark = buf + (p.remark.empty() ? "no reason given in the experiment file" : p.remark);
    }
  }
  return result;
}

std::string formatAbdobTable(const AbdobResult& r) {
  std::ostringstream s;
  char line[256];
  s << "ABDOB paper, Table 1: RMS and peak error (mm) over the path, x and y (base z),\n"
       "from the encoders' forward kinematics | from ground truth | paper RMS (cm read)\n";
  std::snprintf(line, sizeof line, "%-6s %-10s %7s %7s %7s %7s | %7s %7s | %7s %7s\n", "law",
                "plane", "RMS x", "RMS y", "peak x", "peak y", "RMS x", "RMS y", "x", "y");
  s << line;
  for (const AbdobCase& c : r.cases) {
    std::string paper = "      -       -";
    for (const AbdobPaperRow& p : r.paper) {
      if (p.controller != c.controller) continue;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%7.3f %7.3f", p.rms_x, p.rms_y);
      paper = buf;
    }
    std::snprintf(line, sizeof line, "%-6s %-10s %7.3f %7.3f %7.3f %7.3f | %7.3f %7.3f | %s\n",
                  c.controller.c_str(), c.plane.c_str(), c.encoders.x.rms, c.encoders.y.rms,
                  c.encoders.x.peak, c.encoders.y.peak, c.truth.x.rms, c.truth.y.rms,
                  paper.c_str());
    s << line;
  }
  for (const AbdobCase& c : r.cases) {
    if (!c.remark.empty())
      s << "remark: " << c.controller << " " << c.plane << ": " << c.remark << "\n";
  }
  s << "logs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatAbdobJson(const AbdobResult& r) {
  auto axes = [](const AxisErrors& e, double ErrorStats::*field) {
    return nlohmann::json{{"x", e.x.*field}, {"y", e.y.*field}};
  };
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const AbdobCase& c : r.cases) {
    j["cases"].push_back({{"controller", c.controller},
                          {"plane", c.plane},
                          {"rms_error_mm", axes(c.encoders, &ErrorStats::rms)},
                          {"peak_error_mm", axes(c.encoders, &ErrorStats::peak)},
                          {"measured_by", "encoders"},
                          {"ground_truth",
                           {{"rms_error_mm", axes(c.truth, &ErrorStats::rms)},
                            {"peak_error_mm", axes(c.truth, &ErrorStats::peak)}}},
                          {"samples", c.encoders.x.samples},
                          {"files", c.stem}});
    if (!c.remark.empty()) j["cases"].back()["remark"] = c.remark;
  }
  j["paper"] = nlohmann::json::array();
  for (const AbdobPaperRow& p : r.paper) {
    j["paper"].push_back(
        {{"controller", p.controller}, {"rms_error_mm", {{"x", p.rms_x}, {"y", p.rms_y}}}});
  }
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
