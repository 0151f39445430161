// `hilctl experiment NAME`: a scripted experiment, its result.json beside its logs and its
// plot from it (matplotlib, on Debian's python3).
#include <filesystem>
#include <fstream>

#include "hil/util/child_process.h"
#include "hil/util/data_dir.h"
#include "hilctl/abdob_experiment.h"
#include "hilctl/circle_experiment.h"
#include "hilctl/dff_ctc_experiment.h"
#include "hilctl/output_folder.h"
#include "hilctl/session_verbs.h"
#include "hilctl/stiffness_experiment.h"
#include "hilctl/tau_sweep_experiment.h"
#include "hilctl/tracker_calibration_run.h"

namespace hil::client {
namespace {

struct Outcome {
  std::string text, json, out_dir;
};

// One line per experiment.
Outcome runNamed(const std::string& name, const ExperimentOptions& o) {
  if (name == "calibrate") {
    const auto r = runCalibrateExperiment(o);
    return {formatCalibration(r), formatCalibrationJson(r),
            std::filesystem::path(r.file).parent_path().string()};
  }
  if (name == "stiffness") {
    const auto r = runStiffnessExperiment(o);
    return {formatStiffnessTable(r), formatStiffnessJson(r), r.out_dir};
  }
  if (name == "tau-sweep") {
    const auto r = runTauSweep(o);
    return {formatTauSweepTable(r), formatTauSweepJson(r), r.out_dir};
  }
  if (name == "dff-ctc") {
    const auto r = runDffCtcExperiment(o);
    return {formatDffCtcTable(r), formatDffCtcJson(r), r.out_dir};
  }
  if (name == "abdob") {
    const auto r = runAbdobExperiment(o);
    return {formatAbdobTable(r), formatAbdobJson(r), r.out_dir};
  }
  const auto r = runCircleExperiment(o);
  return {formatTable(r), formatJson(r), r.out_dir};
}

class ExperimentVerb : public Verb {
 public:
  const char* name() const override { return "experiment"; }
  const char* help() const override { return "run a scripted experiment"; }
  void options(CLI::App& s) override {
    s.add_option(
         "name", name_,
         "experiment: circle | table1 | tau-sweep | calibrate | stiffness | abdob | dff-ctc")
        ->required()
        ->check(CLI::IsMember(
            {"circle", "table1", "tau-sweep", "calibrate", "stiffness", "abdob", "dff-ctc"}));
    s.add_option("--file", opt_.experiment_file,
                 withDefaultHelp("experiment YAML", "configs/experiments/NAME.yaml"));
    s.add_option("--out", opt_.out_dir,
                 "folder for result.json, the plot and (with --keep) the logs (default: a new "
                 "hilctl-PID folder in the temp directory)");
    s.add_option("--substeps", opt_.substeps,
                 "plant substeps per control period of the private daemon (convergence checks)")
        ->check(CLI::Range(1, 1000));
    s.add_flag("--no-plot", no_plot_, "skip the PNG plot (it needs python3-matplotlib)");
    auto* keep =
        s.add_flag("--keep", keep_,
                   "keep the controller logs, ground truth and daemon logs (.csv, .log: "
                   "table1 about 160 MB); without it they are removed after a run that "
                   "ended well, and result.json, the plot, the summaries and configs stay");
    s.add_flag("--clean", clean_, "remove the logs after the run (the default)")->excludes(keep);
  }
  int run(const GlobalOptions& g) override {
    if (opt_.experiment_file.empty()) {
      opt_.experiment_file = dataPath("configs/experiments/" + name_ + ".yaml");
    }
    // An explicit --emulator means "that daemon"; without it hilctl starts its own.
    if (g.endpoint_given) opt_.emulator_endpoint = g.endpoint;
    opt_.bin_dir = executableDir();
    opt_.curve_key = g.curve_key;
    opt_.server_key = g.server_key;
    opt_.quiet = g.json;
    const Outcome r = runNamed(name_, opt_);
    const std::string result = r.out_dir + "/result.json";
    std::ofstream(result) << r.json << "\n";
    const std::string plot = no_plot_ || name_ == "calibrate" ? "" : plotResult(r, result);
    std::printf("%s", g.json ? (r.json + "\n").c_str() : r.text.c_str());
    if (!g.json && !plot.empty()) std::printf("plot: %s\n", plot.c_str());
    reportOutput(r.out_dir, g.json);
    return 0;
  }

 private:
  std::string plotResult(const Outcome& r, const std::string& result) const {
    const std::string plot = r.out_dir + "/" + name_ + ".png";
    ChildProcess p = ChildProcess::start(
        {"/usr/bin/python3", dataPath("python/plot_experiment.py"), name_, result, plot},
        r.out_dir + "/plot.log");
    const int code = p.wait(std::chrono::minutes(2)).value_or(-1);
    if (code != 0) {
      throw std::runtime_error("plotting failed (exit " + std::to_string(code) + "), see " +
                               r.out_dir + "/plot.log; the results are in " + result);
    }
    return plot;
  }
  // Removes the logs (unless --keep) and says how much the run left behind: a default
  // folder in the temp directory is removed by nothing else.
  void reportOutput(const std::string& out_dir, bool json) const {
    const char* where = opt_.out_dir.empty() ? " (default: a new folder per run)" : "";
    FILE* to = json ? stderr : stdout;
    if (keep_) {
      std::fprintf(to, "output: %s%s, %s kept with the logs\n", out_dir.c_str(), where,
                   formatBytes(folderBytes(out_dir)).c_str());
      return;
    }
    const CleanResult c = cleanFolder(out_dir);
    std::fprintf(to, "output: %s%s, %s kept; removed %llu log files (%s; --keep keeps them)\n",
                 out_dir.c_str(), where, formatBytes(folderBytes(out_dir)).c_str(),
                 static_cast<unsigned long long>(c.removed_files),
                 formatBytes(c.removed_bytes).c_str());
  }
  std::string name_;
  ExperimentOptions opt_;
  bool no_plot_ = false, keep_ = false, clean_ = false;
};

}  // namespace

std::unique_ptr<Verb> experimentVerb() {
  return std::make_unique<ExperimentVerb>();
}

}  // namespace hil::client
