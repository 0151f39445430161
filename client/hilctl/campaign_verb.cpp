// `hilctl campaign FILE`: hands over to hil_arm.campaign on Debian's python3 (Dask is a
// Python engine), with the package and this build's binaries on its paths. The Python
// process replaces hilctl, so Ctrl-C and SIGTERM reach it directly.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hil/util/child_process.h"
#include "hil/util/data_dir.h"
#include "hilctl/campaign_verb.h"

namespace hil::client {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

class CampaignVerb : public Verb {
 public:
  const char* name() const override { return "campaign"; }
  const char* help() const override {
    return "run a campaign (configs/campaigns/*.yaml) of lockstep runs on Dask";
  }
  void options(CLI::App& s) override {
    s.add_option("file", file_, "campaign YAML")->required()->check(CLI::ExistingFile);
    s.add_option("--out", out_, "results folder (default: a new temp folder)");
    s.add_option("--scheduler", scheduler_,
                 "a Dask scheduler's address (tcp://HOST:8786) or its --scheduler-file; "
                 "default: a LocalCluster");
    s.add_option("--workers", workers_, "LocalCluster workers (default: the cores)")
        ->check(CLI::Range(1, 1024));
    s.add_flag("--sequential", sequential_, "no Dask: the runs one after another");
    s.add_flag("--resume", resume_, "go on with --out's results: finished runs are kept");
    s.add_option("--run", runs_, "only this run (repeatable): repeats a run alone");
    s.add_flag("--list", list_, "print the runs and their parameters");
    s.add_flag("--no-plot", no_plot_, "no PNG plots");
    s.add_flag("--keep", keep_,
               "keep each run's logs (controller CSVs, ground truth: about 20 MB a run); "
               "without it a run that ended well keeps its result.json and configs");
  }
  int run(const GlobalOptions& g) override {
    std::vector<std::string> args{kPython, "-m", "hil_arm.campaign", file_};
    auto add = [&](const char* flag, const std::string& v) {
      if (!v.empty()) args.insert(args.end(), {flag, v});
    };
    add("--out", out_);
    add("--scheduler", scheduler_);
    if (workers_ > 0) add("--workers", std::to_string(workers_));
    for (const int r : runs_) add("--run", std::to_string(r));
    for (const auto& [on, flag] : {std::pair{sequential_, "--sequential"},
                                   {resume_, "--resume"},
                                   {list_, "--list"},
                                   {no_plot_, "--no-plot"},
                                   {keep_, "--keep"},
                                   {g.json, "--json"}}) {
      if (on) args.emplace_back(flag);
    }
    execPython(args);
  }

 private:
  [[noreturn]] static void execPython(const std::vector<std::string>& args) {
    const std::filesystem::path bin = executableDir();
    const std::string python_dir = dataPath("python");
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = old && *old ? python_dir + ":" + old : python_dir;
    setenv("PYTHONPATH", path.c_str(), 1);
    setenv("HIL_BUILD_DIR", bin.parent_path().c_str(), 1);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kPython, argv.data());
    throw std::runtime_error(std::string("cannot run ") + kPython + ": " + std::strerror(errno));
  }
  std::string file_, out_, scheduler_;
  int workers_ = 0;
  std::vector<int> runs_;
  bool sequential_ = false, resume_ = false, list_ = false, no_plot_ = false, keep_ = false;
};

}  // namespace

std::unique_ptr<Verb> campaignVerb() {
  return std::make_unique<CampaignVerb>();
}

}  // namespace hil::client
