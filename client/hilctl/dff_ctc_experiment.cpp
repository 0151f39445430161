#include "hilctl/dff_ctc_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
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

struct DffCtcCaseSpec {
  std::string plant, controller, period;
  double payload_kg;
};

// One reading of the arm: its emulator file per period, its controller files per law
// (each calibrated on that plant's baseline row).
struct DffCtcPlant {
  std::map<std::string, std::string> periods, controllers;  // name: emulator / controller file
};

struct DffCtcSpec {
  std::map<std::string, DffCtcPlant> plants;
  std::vector<DffCtcCaseSpec> cases;
  std::vector<DffCtcPaperRow> paper;
  std::string tag, settle_tag = "settle";
};

std::map<std::string, std::string> files(const YamlReader& exp, const std::string& key) {
  std::map<std::string, std::string> out;
  const YamlReader m = exp.child(key);
  for (const auto& kv : m.node())
    out[kv.first.as<std::string>()] = m.path(kv.first.as<std::string>());
  return out;
}

// `plants: {NAME: {periods: ..., controllers: ...}}`, or one plant, "real", from the
// top-level `periods` and `controllers` of a file written before there were two.
std::map<std::string, DffCtcPlant> readPlants(const YamlReader& exp) {
  std::map<std::string, DffCtcPlant> out;
  if (!exp.has("plants")) {
    out["real"] = {files(exp, "periods"), files(exp, "controllers")};
    return out;
  }
  if (exp.has("periods") || exp.has("controllers"))
    exp.fail("plants", "give periods and controllers per plant, not beside 'plants' too");
  const YamlReader plants = exp.child("plants");
  for (const auto& kv : plants.node()) {
    const YamlReader p = plants.child(kv.first.as<std::string>());
    p.onlyKeys({"periods", "controllers"});
    out[kv.first.as<std::string>()] = {files(p, "periods"), files(p, "controllers")};
  }
  return out;
}

DffCtcCaseSpec readCase(const YamlReader& c, const std::map<std::string, DffCtcPlant>& plants) {
  c.onlyKeys({"plant", "controller", "payload_kg", "period"});
  DffCtcCaseSpec k{c.text("plant", "real"), c.text("controller"), c.text("period"),
                   c.number("payload_kg", 0.0, 50.0)};
  const auto p = plants.find(k.plant);
  if (p == plants.end()) c.fail("plant", "not listed under 'plants'");
  if (!p->second.controllers.count(k.controller))
    c.fail("controller", "not listed under the plant's 'controllers'");
  if (!p->second.periods.count(k.period))
    c.fail("period", "not listed under the plant's 'periods'");
  return k;
}

DffCtcSpec readDffCtcSpec(const std::string& file) {
  const YamlReader exp = YamlReader::load(file);
  exp.onlyKeys(
      {"description", "plants", "periods", "controllers", "cases", "paper", "evaluate", "program"});
  DffCtcSpec s{readPlants(exp), {}, {}, exp.text("evaluate", "line")};
  for (const YamlReader& c : exp.list("cases")) s.cases.push_back(readCase(c, s.plants));
  if (s.cases.empty()) exp.fail("cases", "no cases");
  if (exp.has("paper")) {
    for (const YamlReader& p : exp.list("paper")) {
      p.onlyKeys({"plant", "controller", "payload_kg", "max_um", "tolerance_um", "remark"});
      s.paper.push_back({p.text("plant", ""), p.text("controller"), p.number("payload_kg", 0, 50),
                         p.number("max_um", 0, 1e6), p.number("tolerance_um", 0, 1e6, 0.0),
                         p.text("remark", "")});
    }
  }
  return s;
}

PathErrorUm pathError(const std::vector<PathSample>& pts) {
  PathErrorUm e;
  double sum2 = 0.0;
  for (const PathSample& p : pts) {
    const Eigen::Vector3d d = (p.truth - p.ref) * 1e6;
    e.max = std::max(e.max, d.norm());
    e.max_x = std::max(e.max_x, std::abs(d.x()));
    e.max_y = std::max(e.max_y, std::abs(d.y()));
    e.max_z = std::max(e.max_z, std::abs(d.z()));
    sum2 += d.squaredNorm();
  }
  e.samples = pts.size();
  e.rms = pts.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(pts.size()));
  return e;
}

// Path error (um), joint errors (urad) and torques over the line and the hold after it.
void writeErrors(const std::string& path, const std::vector<PathSample>& pts,
                 const ControllerLog& log) {
  std::ofstream out(path);
  out << "time_s,error_x_um,error_y_um,error_z_um";
  for (int j = 1; j <= log.joints; ++j) out << ",joint_error" << j << "_urad";
  for (int j = 1; j <= log.joints; ++j) out << ",tau_cmd" << j << "_nm";
  out << "\n";
  out.precision(9);
  for (const PathSample& p : pts) {
    const Eigen::Vector3d d = (p.truth - p.ref) * 1e6;
    out << static_cast<double>(p.time_ns) * 1e-9 << ',' << d.x() << ',' << d.y() << ',' << d.z();
    const auto j = static_cast<size_t>(log.joints);
    for (size_t i = 0; i < j; ++i)
      out << ',' << (log.q_ref[p.row][i] - log.q_motor[p.row][i]) * 1e6;
    for (size_t i = 0; i < j; ++i) out << ',' << log.torque_command[p.row][i];
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

DffCtcCase evaluate(const DffCtcCaseSpec& c, const std::string& stem, const DffCtcSpec& spec,
                    const std::vector<TruthPoint>& truth) {
  const ControllerLog log = readControllerLog(stem + ".csv");
  const std::vector<SummaryWindow> windows = readSummaryWindows(stem + ".json");
  const SummaryWindow line = findWindow(windows, spec.tag, stem + ".json");
  std::vector<PathSample> pts = pathSamples(log, truth, line.segment);
  DffCtcCase out{c.plant, c.controller, c.period, c.payload_kg, pathError(pts), {}, stem, {}};
  for (const SummaryWindow& w : windows) {
    if (w.tag != spec.settle_tag) continue;
    const std::vector<PathSample> hold = pathSamples(log, truth, w.segment);
    out.settle = pathError(hold);
    pts.insert(pts.end(), hold.begin(), hold.end());
  }
  writeErrors(stem + "-errors.csv", pts, log);
  return out;
}

// The paper's row for a case: its law and load, and its plant unless the row names none.
bool rowFor(const DffCtcPaperRow& p, const DffCtcCase& c) {
  return p.controller == c.controller && std::abs(p.payload_kg - c.payload_kg) < 1e-9 &&
         (p.plant.empty() || p.plant == c.plant);
}

// A remark on each case whose max axis is beyond its paper row's tolerance, with why.
void markBeyondThePaper(DffCtcResult& result) {
  for (DffCtcCase& c : result.cases) {
    for (const DffCtcPaperRow& p : result.paper) {
      if (!rowFor(p, c)) continue;
      if (p.tolerance_um <= 0.0 || std::abs(c.line.maxAxis() - p.max_um) <= p.tolerance_um)
        continue;
      char buf[128];
      std::snprintf(buf, sizeof buf,
                    "max axis %.1f um against the paper's %.0f +- %.0f: ", c.line.maxAxis(),
                    p.max_um, p.tolerance_um);
      c.remark = buf + (p.remark.empty() ? "no reason given in the experiment file" : p.remark);
    }
  }
}

}  // namespace

double PathErrorUm::maxAxis() const {
  return std::max({max_x, max_y, max_z});
}

DffCtcResult runDffCtcExperiment(const ExperimentOptions& opt) {
  const DffCtcSpec spec = readDffCtcSpec(opt.experiment_file);
  DffCtcResult result;
  result.paper = spec.paper;
  auto emulatorFile = [&](const DffCtcCaseSpec& c) {
    return spec.plants.at(c.plant).periods.at(c.period);
  };
  std::string scenario = emulatorFile(spec.cases.front());
  ExperimentSession run(opt, scenario);
  result.out_dir = run.outDir();
  for (size_t i = 0; i < spec.cases.size(); ++i) {
    const DffCtcCaseSpec& c = spec.cases[i];
    if (emulatorFile(c) != scenario) run.session().loadScenario(scenario = emulatorFile(c));
    run.session().setPayload(c.payload_kg);
    run.session().reset();
    char name[96];
    std::snprintf(name, sizeof name, "/case%zu-%s-%s-%.1fkg-%s", i + 1, c.plant.c_str(),
                  c.controller.c_str(), c.payload_kg, c.period.c_str());
    const std::string stem = result.out_dir + name;
    run.setCase(
        {static_cast<int>(i + 1), static_cast<int>(spec.cases.size()), std::strchr(name, '-') + 1});
    const std::vector<TruthPoint> truth =
        run.runController(stem, {"--config", spec.plants.at(c.plant).controllers.at(c.controller),
                                 "--program", opt.experiment_file, "--log", stem + ".csv",
                                 "--summary", stem + ".json", "--name", "hilctl-" + c.controller});
    result.cases.push_back(evaluate(c, stem, spec, truth));
    if (!opt.quiet) {
      const PathErrorUm& e = result.cases.back().line;
      std::fprintf(stderr,
                   "hilctl: case %zu of %zu (%s plant, %s, %.1f kg, %s): max %.1f um (axis %.1f)\n",
                   i + 1, spec.cases.size(), c.plant.c_str(), c.controller.c_str(), c.payload_kg,
                   c.period.c_str(), e.max, e.maxAxis());
    }
  }
  run.session().setPayload(0.0);
  markBeyondThePaper(result);
  return result;
}

std::string formatDffCtcTable(const DffCtcResult& r) {
  std::ostringstream s;
  char line[256];
  s << "DFF vs CTC on the RV-2AJ: path error over the line (um, ground truth); max axis is\n"
       "the largest of max |x|, |y|, |z|, as the paper's maximum error is read; settle: the\n"
       "0.5 s hold after it\n";
  std::snprintf(line, sizeof line, "%-5s %-4s %7s %6s %8s %8s %7s %7s %7s %7s | %8s | %s\n",
                "plant", "law", "payload", "period", "max axis", "max norm", "RMS", "max x",
                "max y", "max z", "settle", "paper max");
  s << line;
  for (const DffCtcCase& c : r.cases) {
    std::string paper = "-";
    for (const DffCtcPaperRow& p : r.paper) {
      if (rowFor(p, c)) paper = std::to_string(static_cast<int>(std::lround(p.max_um)));
    }
    std::snprintf(line, sizeof line,
                  "%-5s %-4s %4.1f kg %6s %8.1f %8.1f %7.1f %7.1f %7.1f %7.1f | %8.1f | %s\n",
                  c.plant.c_str(), c.controller.c_str(), c.payload_kg, c.period.c_str(),
                  c.line.maxAxis(), c.line.max, c.line.rms, c.line.max_x, c.line.max_y,
                  c.line.max_z, c.settle.max, paper.c_str());
    s << line;
  }
  for (const DffCtcCase& c : r.cases) {
    if (c.remark.empty()) continue;
    std::snprintf(line, sizeof line, "remark: %s plant, %s %.1f kg %s: ", c.plant.c_str(),
                  c.controller.c_str(), c.payload_kg, c.period.c_str());
    s << line << c.remark << "\n";
  }
  s << "logs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatDffCtcJson(const DffCtcResult& r) {
  auto errors = [](const PathErrorUm& e) {
    return nlohmann::json{{"max", e.max},        {"rms", e.rms},     {"max_axis", e.maxAxis()},
                          {"max_x", e.max_x},    {"max_y", e.max_y}, {"max_z", e.max_z},
                          {"samples", e.samples}};
  };
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const DffCtcCase& c : r.cases) {
    j["cases"].push_back({{"plant", c.plant},
                          {"controller", c.controller},
                          {"payload_kg", c.payload_kg},
                          {"period", c.period},
                          {"path_error_um", errors(c.line)},
                          {"settle_error_um", errors(c.settle)},
                          {"files", c.stem}});
    if (!c.remark.empty()) j["cases"].back()["remark"] = c.remark;
  }
  j["paper"] = nlohmann::json::array();
  for (const DffCtcPaperRow& p : r.paper) {
    j["paper"].push_back({{"controller", p.controller},
                          {"payload_kg", p.payload_kg},
                          {"path_error_um", {{"max", p.max_um}}}});
    if (!p.plant.empty()) j["paper"].back()["plant"] = p.plant;
  }
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
