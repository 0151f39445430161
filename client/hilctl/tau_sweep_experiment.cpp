#include "hilctl/tau_sweep_experiment.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "hil/util/biquad.h"
#include "hil/util/yaml_reader.h"
#include "hilctl/experiment_session.h"
#include "hilctl/tracker_calibration_run.h"

namespace hil::client {
namespace {

struct Disturbance {
  std::string name;
  v3::WrenchProfile profile;
};

// Forward and backward through the low-pass: no phase shift, so no lag in the peaks.
std::vector<Eigen::Vector3d> zeroPhaseLowPass(const std::vector<TruthPoint>& truth, double hz,
                                              double period_s) {
  std::vector<Eigen::Vector3d> y(truth.size());
  if (truth.empty()) return y;
  Biquad<Eigen::Vector3d> f(butterworthLowPass(hz, period_s), truth.front().flange);
  for (size_t k = 0; k < truth.size(); ++k) y[k] = f.step(truth[k].flange);
  f.reset(y.back());
  for (size_t k = truth.size(); k-- > 0;) y[k] = f.step(y[k]);
  return y;
}

// Peak displacement from the position held when the force starts, and peak acceleration
// (second differences of the 1 kHz ground truth) after it starts.
TauPoint measure(const std::vector<TruthPoint>& truth, int64_t start_ns, double tau) {
  TauPoint p;
  p.tau_s = tau;
  const TruthPoint* held = nullptr;
  for (const TruthPoint& t : truth) {
    if (t.time_ns <= start_ns) held = &t;
  }
  if (!held) throw std::runtime_error("no ground truth before the force starts");
  if (truth.size() < 3) throw std::runtime_error("too little ground truth");
  const double period = static_cast<double>(truth[1].time_ns - truth[0].time_ns) * 1e-9;
  const std::vector<Eigen::Vector3d> band = zeroPhaseLowPass(truth, kAccelBandHz, period);
  for (size_t k = 1; k + 1 < truth.size(); ++k) {
    if (truth[k].time_ns < start_ns) continue;
    p.peak_error_mm = std::max(p.peak_error_mm, (truth[k].flange - held->flange).norm() * 1e3);
    const double dt = static_cast<double>(truth[k + 1].time_ns - truth[k].time_ns) * 1e-9;
    const Eigen::Vector3d a =
        (truth[k + 1].flange - 2.0 * truth[k].flange + truth[k - 1].flange) / (dt * dt);
    p.peak_accel_m_s2 = std::max(p.peak_accel_m_s2, a.norm());
    const Eigen::Vector3d ab = (band[k + 1] - 2.0 * band[k] + band[k - 1]) / (dt * dt);
    p.peak_accel_band_m_s2 = std::max(p.peak_accel_band_m_s2, ab.norm());
  }
  const int64_t end_from = truth.back().time_ns - std::llround(kEndWindowS * 1e9);
  double sum = 0.0;
  int count = 0;
  for (const TruthPoint& t : truth) {
    if (t.time_ns < end_from || t.time_ns < start_ns) continue;
    sum += (t.flange - held->flange).norm() * 1e3;
    ++count;
  }
  p.end_error_mm = count ? sum / count : 0.0;
  return p;
}

std::vector<Disturbance> readDisturbances(const YamlReader& exp, double settle) {
  std::vector<Disturbance> disturbances;
  for (const YamlReader& d : exp.list("disturbances")) {
    d.onlyKeys({"name", "shape", "force_n", "frequency_hz"});
    Disturbance dist;
    dist.name = d.text("name");
    const std::string shape = d.text("shape");
    if (shape == "sinusoid") {
      dist.profile.set_shape(v3::WrenchProfile::SHAPE_SINUSOID);
    } else if (shape == "square") {
      dist.profile.set_shape(v3::WrenchProfile::SHAPE_SQUARE);
    } else if (shape == "constant") {
      dist.profile.set_shape(v3::WrenchProfile::SHAPE_CONSTANT);
    } else {
      d.fail("shape", "must be sinusoid, square or constant");
    }
    const auto f = d.numbers("force_n", 3, -1000.0, 1000.0);
    dist.profile.mutable_force_n()->set_x(f[0]);
    dist.profile.mutable_force_n()->set_y(f[1]);
    dist.profile.mutable_force_n()->set_z(f[2]);
    dist.profile.set_frequency_hz(d.number("frequency_hz", 0.0, 1000.0, 0.0));
    dist.profile.set_start_time_ns(std::llround(settle * 1e9));
    disturbances.push_back(dist);
  }
  return disturbances;
}

// One run: the arm at rest, the disturbance on, `config` with DPF time constant `tau`
// (0: the config's own, the reference controller's run).
TauPoint runOne(ExperimentSession& run, const ExperimentOptions& opt, const Disturbance& d,
                const std::string& config, double tau, const std::string& calibration) {
  run.session().setPayload(0.0);
  run.session().reset();  // at rest, time 0, no force
  run.session().setWrench(d.profile);
  const std::string stem =
      run.outDir() + "/" + d.name + "-tau" + (tau > 0 ? std::to_string(tau) : "ref");
  std::vector<std::string> args{"--config",          config,  "--program",
                                opt.experiment_file, "--log", stem + ".csv"};
  if (tau > 0) args.insert(args.end(), {"--set", "dob.dpf_tau_s=" + std::to_string(tau)});
  if (!calibration.empty()) addCalibrationArgs(args, calibration);
  const TauPoint p = measure(run.runController(stem, args), d.profile.start_time_ns(), tau);
  if (!opt.quiet) {
    std::fprintf(stderr, "hilctl: %s, tau %s: peak error %.3f mm, peak acceleration %.3f m/s^2\n",
                 d.name.c_str(), tau > 0 ? std::to_string(tau).c_str() : "-", p.peak_error_mm,
                 p.peak_accel_m_s2);
  }
  return p;
}

}  // namespace

TauSweepResult runTauSweep(const ExperimentOptions& opt) {
  const YamlReader exp = YamlReader::load(opt.experiment_file);
  exp.onlyKeys({"description", "emulator_config", "controller", "reference_controller", "taus_s",
                "disturbances", "settle_s", "program", "tracker_calibration"});
  const YAML::Node tau_nodes = exp.node()["taus_s"];
  if (!tau_nodes.IsSequence() || tau_nodes.size() == 0)
    exp.fail("taus_s", "expected a list of time constants");
  const std::vector<double> taus = exp.numbers("taus_s", tau_nodes.size(), 1e-4, 1e3);
  const double settle = exp.number("settle_s", 0.0, 60.0, 0.5);
  const std::vector<Disturbance> disturbances = readDisturbances(exp, settle);

  ExperimentSession run(opt, exp.path("emulator_config"));
  TauSweepResult result;
  result.out_dir = run.outDir();
  std::string calibration;  // the tracker-fed DPF needs the tracker's HTMs
  if (exp.has("tracker_calibration")) {
    calibration = calibrateTracker(run, loadCalibrationSpec(exp.path("tracker_calibration")),
                                   result.out_dir + "/tracker-calibration")
                      .file;
  }
  for (const Disturbance& d : disturbances) {
    TauSeries s;
    s.disturbance = d.name;
    for (double tau : taus)
      s.points.push_back(runOne(run, opt, d, exp.path("controller"), tau, calibration));
    if (exp.has("reference_controller"))
      s.reference = runOne(run, opt, d, exp.path("reference_controller"), 0.0, calibration);
    result.series.push_back(s);
  }
  run.session().setWrench([] {
    v3::WrenchProfile none;
    none.set_shape(v3::WrenchProfile::SHAPE_NONE);
    return none;
  }());
  return result;
}

std::string formatTauSweepTable(const TauSweepResult& r) {
  std::ostringstream s;
  char line[200];
  s << "DPF time constant sweep, 20 N at the flange, holding the home pose (ground truth)\n";
  for (const TauSeries& series : r.series) {
    s << series.disturbance << ":\n";
    std::snprintf(line, sizeof line, "  %10s %16s %15s %20s %21s\n", "tau (s)", "peak error (mm)",
                  "at end (mm)", "peak accel (m/s^2)", "below 20 Hz (m/s^2)");
    s << line;
    auto row = [&](const char* label, const TauPoint& p) {
      std::snprintf(line, sizeof line, "  %10s %16.4f %15.4f %20.4f %21.4f\n", label,
                    p.peak_error_mm, p.end_error_mm, p.peak_accel_m_s2, p.peak_accel_band_m_s2);
      s << line;
    };
    for (const TauPoint& p : series.points) row(std::to_string(p.tau_s).substr(0, 6).c_str(), p);
    row("no DPF", series.reference);
  }
  s << "logs: " << r.out_dir << "\n";
  return s.str();
}

std::string formatTauSweepJson(const TauSweepResult& r) {
  nlohmann::json j;
  j["series"] = nlohmann::json::array();
  for (const TauSeries& series : r.series) {
    nlohmann::json pts = nlohmann::json::array();
    auto point = [](const TauPoint& p) {
      return nlohmann::json{{"tau_s", p.tau_s},
                            {"peak_error_mm", p.peak_error_mm},
                            {"end_error_mm", p.end_error_mm},
                            {"peak_accel_m_s2", p.peak_accel_m_s2},
                            {"peak_accel_band_m_s2", p.peak_accel_band_m_s2}};
    };
    for (const TauPoint& p : series.points) pts.push_back(point(p));
    j["series"].push_back({{"disturbance", series.disturbance},
                           {"points", pts},
                           {"reference", point(series.reference)}});
  }
  j["accel_band_hz"] = kAccelBandHz;
  j["out_dir"] = r.out_dir;
  return j.dump();
}

}  // namespace hil::client
