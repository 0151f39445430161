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
  std::string controller, period;
  double payload_kg;
};

struct DffCtcSpec {
  std::map<std::string, std::string> periods, controllers;  // name: emulator / controller file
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

DffCtcSpec readDffCtcSpec(const std::string& file) {
  const YamlReader exp = YamlReader::load(file);
  exp.onlyKeys({"description", "periods", "controllers", "cases", "paper", "evaluate", "program"});
  DffCtcSpec s{
      files(exp, "periods"), files(exp, "controllers"), {}, {}, exp.text("evaluate", "line")};
  for (const YamlReader& c : exp.list("cases")) {
    c.onlyKeys({"controller", "payload_kg", "period"});
    DffCtcCaseSpec k{c.text("controller"), c.text("period"), c.number("payload_kg", 0.0, 50.0)};
    if (!s.controllers.count(k.controller)) c.fail("controller", "not listed under 'controllers'");
    if (!s.periods.count(k.period)) c.fail("period", "not listed under 'periods'");
    s.cases.push_back(k);
  }
  if (s.cases.empty()) exp.fail("cases", "no cases");
  if (exp.has("paper")) {
    for (const YamlReader& p : exp.list("paper")) {
      p.onlyKeys({"controller", "payload_kg", "max_um", "tolerance_um", "remark"});
      s.paper.push_back({p.text("controller"), p.number("payload_kg", 0, 50),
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
  DffCtcCase out{c.controller, c.period, c.payload_kg, pathError(pts), {}, stem, {}};
  for (const SummaryWindow& w : windows) {
    if (w.tag != spec.settle_tag) continue;
    const std::vector<PathSample> hold = pathSamples(log, truth, w.segment);
    out.settle = pathError(hold);
    pts.insert(pts.end(), hold.begin(), hold.end());
  }
  writeErrors(stem + "-errors.csv", pts, log);
  return out;
}

}  // namespace

double PathErrorUm::maxAxis() const {
  return std::max({max_x, max_y, max_z});
}

DffCtcResult runDffCtcExperiment(const ExperimentOptions& opt) {
  const DffCtcSpec spec = readDffCtcSpec(opt.experiment_file);
  DffCtcResult result;
  result.paper = spec.paper;
  std::string period = spec.cases.front().period;
  ExperimentSession run(opt, spec.periods.at(period));
  result.out_dir = run.outDir();
  for (size_t i = 0; i < spec.cases.size(); ++i) {
    const DffCtcCaseSpec& c = spec.cases[i];
    if (c.period != period) run.session().loadScenario(spec.periods.at(period = c.period));
    run.session().setPayload(c.payload_kg);
    run.session().reset();
    char name[64];
    std::snprintf(name, sizeof name, "/case%zu-%s-%.1fkg-%s", i + 1, c.controller.c_str(),
                  c.payload_kg, c.period.c_str());
    const std::string stem = result.out_dir + name;
    run.setCase(
        {static_cast<int>(i + 1), static_cast<int>(spec.cases.size()), std::strchr(name, '-') + 1});
    const std::vector<TruthPoint> truth =
        run.runController(stem, {"--config", spec.controllers.at(c.controller), "--program",
                                 opt.experiment_file, "--log", stem + ".csv", "--summary",
                                 stem + ".json", "--name", "hilctl-" + c.controller});
    result.cases.push_back(evaluate(c, stem, spec, truth));
    if (!opt.quiet) {
      const PathErrorUm& e = result.cases.back().line;
      std::fprintf(stderr, "hilctl: case %zu of %zu (%s, %.1f kg, %s): max %.1f um (axis %.1f)\n",
                   i + 1, spec.cases.size(), c.controller.c_str(), c.payload_kg, c.period.c_str(),
                   e.max, e.maxAxis());
    }
  }
  run.session().setPayload(0.0);
  for (DffCtcCase& c : result.cases) {
    for (const DffCtcPaperRow& p : result.paper) {
      if (p.controller != c.controller || std::abs(p.payload_kg - c.payload_kg) > 1e-9) continue;
      if (p.tolerance_um <= 0.0 || std::abs(c.line.maxAxis() - p.max_um) <= p.tolerance_um)
        continue;
      char buf[128];
      std::snprintf(buf, sizeof buf,
                    "max axis %.1f um against the paper's %.0f +- %.0f: ", c.line.maxAxis(),
                    p.max_um, p.tolerance_um);
      c.remark = buf + (p.remark.empty() ? "no reason given in the experiment file" : p.remark);
    }
  }
  return result;
}

std::string formatDffCtcTable(const DffCtcResult& r) {
  std::ostringstream s;
  char line[256];
  s << "DFF vs CTC on the RV-2AJ: path error over the line (um, ground truth); max axis is\n"
       "the largest of max |x|, |y|, |z|, as the paper's maximum error is read; settle: the\n"
       "0.5 s hold after it\n";
  std::snprintf(line, sizeof line, "%-4s %7s %6s %8s %8s %7s %7s %7s %7s | %8s | %s\n", "law",
                "payload", "period", "max axis", "max norm", "RMS", "max x", "max y", "max z",
                "settle", "paper max");
  s << line;
  for (const DffCtcCase& c : r.cases) {
    std::string paper = "-";
    for (const DffCtcPaperRow& p : r.paper) {
      if (p.controller == c.controller && std::abs(p.payload_kg - c.payload_kg) < 1e-9)
        paper = std::to_string(static_cast<int>(std::lround(p.max_um)));
    }
    std::snprintf(
        line, sizeof line, "%-4s %4.1f kg %6s %8.1f %8.1f %7.1f %7.1f %7.1f %7.1f | %8.1f | %s\n",
        c.controller.c_str(), c.payload_kg, c.period.c_str(), c.line.maxAxis(), c.line.max,
        c.line.rms, c.line.max_x, c.line.max_y, c.line.max_z, c.settle.max, paper.c_str());
    s << line;
  }
  for (const DffCtcCase& c : r.cases) {
    if (c.remark.empty()) continue;
    std::snprintf(line, sizeof line, "remark: %s %.1f kg %s: ", c.controller.c_str(), c.payload_kg,
                  c.period.c_str());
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
    j["cases"].push_back({{"controller", c.controller},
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
  }
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
