#include "hilctl/circle_experiment.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hil/util/yaml_reader.h"
#include "hilctl/experiment_session.h"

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
  std::ifstream in(summary_path);
  if (!in) throw std::runtime_error("hil-controller wrote no summary " + summary_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& w : j.at("windows")) {
    if (w.at("tag") != "contour") continue;
    if (w.at("type") != "circle")
      throw std::runtime_error("the 'contour' segment must be a circle");
    Window win;
    win.t_start_ns = w.at("t_start_ns");
    win.t_end_ns = w.at("t_end_ns");
    const auto& c = w.at("center_m");
    win.circle.center = Eigen::Vector3d(c[0], c[1], c[2]);
    win.circle.radius = w.at("radius_m");
    return win;
  }
  throw std::runtime_error("the program has no segment tagged 'contour'");
}

ErrorStats contourError(const std::vector<TruthPoint>& truth, const Window& w) {
  std::vector<double> e;
  for (const TruthPoint& p : truth) {
    if (p.time_ns < w.t_start_ns || p.time_ns > w.t_end_ns) continue;
    e.push_back(distanceToCircle(w.circle, p.flange) * 1e3);
  }
  if (e.empty()) throw std::runtime_error("no ground truth inside the contour window");
  return statistics(e);
}

}  // namespace

ExperimentResult runCircleExperiment(const ExperimentOptions& opt) {
  const YamlReader exp = YamlReader::load(opt.experiment_file);
  exp.onlyKeys({"emulator_config", "controllers", "cases", "paper", "program", "description"});
  std::map<std::string, std::string> controllers;
  const YamlReader ctl = exp.child("controllers");
  for (const auto& kv : ctl.node()) {
    const std::string name = kv.first.as<std::string>();
    controllers[name] = ctl.path(name);
  }
  std::vector<CaseSpec> cases;
  for (const YamlReader& c : exp.list("cases")) {
    c.onlyKeys({"controller", "payload_kg"});
    CaseSpec s{c.text("controller"), c.number("payload_kg", 0.0, 50.0)};
    if (!controllers.count(s.controller)) c.fail("controller", "not listed under 'controllers'");
    cases.push_back(s);
  }
  ExperimentResult result;
  if (exp.has("paper")) {
    for (const YamlReader& p : exp.list("paper")) {
      PaperRow row;
      row.controller = p.text("controller");
      row.payload_kg = p.number("payload_kg", 0.0, 50.0);
      row.stats.peak = p.number("peak", 0.0, 1e3);
      row.stats.rms = p.number("rms", 0.0, 1e3);
      row.stats.std = p.number("std", 0.0, 1e3);
      result.paper.push_back(row);
    }
  }

  ExperimentSession run(opt.emulator_endpoint, exp.path("emulator_config"), opt.bin_dir,
                        opt.out_dir, opt.quiet);
  result.out_dir = run.outDir();
  int index = 0;
  for (const CaseSpec& c : cases) {
    ++index;
    const std::string stem = result.out_dir + "/case" + std::to_string(index) + "-" + c.controller;
    run.session().setPayload(c.payload_kg);
    run.session().reset();
    const std::vector<TruthPoint> truth = run.runController(
        stem, {"--config", controllers.at(c.controller), "--program", opt.experiment_file, "--log",
               stem + ".csv", "--summary", stem + ".json", "--name", "hilctl-" + c.controller});
    const Window w = readContourWindow(stem + ".json");
    result.cases.push_back({c.controller, c.payload_kg, contourError(truth, w)});
    if (!opt.quiet) {
      std::fprintf(stderr, "hilctl: case %d (%s, %.1f kg): RMS %.3f mm over %zu samples\n", index,
                   c.controller.c_str(), c.payload_kg, result.cases.back().contour_mm.rms,
                   result.cases.back().contour_mm.samples);
    }
  }
  run.session().setPayload(0.0);
  return result;
}

std::string formatTable(const ExperimentResult& r) {
  std::ostringstream s;
  char line[256];
  s << "Circle r = 100 mm in the xy plane: contour error from ground truth (mm)\n";
  std::snprintf(line, sizeof line, "%-14s %8s %7s %7s %7s   %-22s\n", "controller", "payload",
                "peak", "RMS", "STD", "paper peak / RMS / STD");
  s << line;
  for (const CaseResult& c : r.cases) {
    std::string paper = "-";
    for (const PaperRow& p : r.paper) {
      if (p.controller == c.controller && std::abs(p.payload_kg - c.payload_kg) < 1e-9) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f / %.2f / %.2f", p.stats.peak, p.stats.rms,
                      p.stats.std);
        paper = buf;
      }
    }
    std::snprintf(line, sizeof line, "%-14s %5.1f kg %7.3f %7.3f %7.3f   %-22s\n",
                  c.controller.c_str(), c.payload_kg, c.contour_mm.peak, c.contour_mm.rms,
                  c.contour_mm.std, paper.c_str());
    s << line;
  }
  // RMS increase under payload, per controller, against its own unloaded case.
  for (const CaseResult& loaded : r.cases) {
    if (loaded.payload_kg == 0.0) continue;
    for (const CaseResult& base : r.cases) {
      if (base.controller != loaded.controller || base.payload_kg != 0.0) continue;
      std::snprintf(line, sizeof line, "RMS increase with %.1f kg, %s: %.3f mm\n",
                    loaded.payload_kg, loaded.controller.c_str(),
                    loaded.contour_mm.rms - base.contour_mm.rms);
      s << line;
    }
  }
  s << "logs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatJson(const ExperimentResult& r) {
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const CaseResult& c : r.cases) {
    j["cases"].push_back(
        {{"controller", c.controller},
         {"payload_kg", c.payload_kg},
         {"contour_error_mm",
          {{"peak", c.contour_mm.peak}, {"rms", c.contour_mm.rms}, {"std", c.contour_mm.std}}},
         {"samples", c.contour_mm.samples}});
  }
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
