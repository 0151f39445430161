#include "hilctl/experiment_session.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "hil/net/curve_keys.h"
#include "hil/util/child_process.h"

namespace hil::client {

ExperimentSession::ExperimentSession(const ExperimentOptions& opt,
                                     const std::string& emulator_config)
    : bin_dir_(opt.bin_dir), out_dir_(opt.out_dir), quiet_(opt.quiet) {
  if (!opt.curve_key.empty()) {
    curve_args_ = {"--curve-key", opt.curve_key, "--server-key", opt.server_key};
  }
  if (out_dir_.empty()) {
    out_dir_ =
        (std::filesystem::temp_directory_path() / ("hilctl-" + std::to_string(getpid()))).string();
  }
  std::filesystem::create_directories(out_dir_);
  std::string endpoint = opt.emulator_endpoint;
  if (!endpoint.empty() && opt.substeps > 0)
    throw std::runtime_error("--substeps applies to a private daemon, not to --emulator's");
  if (endpoint.empty()) {
    std::vector<std::string> args;
    if (opt.substeps > 0) args = {"--substeps", std::to_string(opt.substeps)};
    daemon_ = std::make_unique<PrivateDaemon>(bin_dir_ + "/hil-emulator", emulator_config,
                                              out_dir_ + "/emulator.log", args);
    endpoint = daemon_->sessionEndpoint();
  }
  // A private daemon is on ipc: open; a named one may need the keys.
  session_ = std::make_unique<session::SessionClient>(
      ctx_, endpoint, std::chrono::milliseconds(5000),
      daemon_ ? net::Security{} : net::curveClient(opt.curve_key, opt.server_key));
  if (daemon_) curve_args_.clear();
  const DaemonStatus status = session_->status();
  drive_endpoint_ = status.drive_endpoint;
  if (status.timing_mode != TimingMode::kLockstep && !quiet_) {
    std::fprintf(stderr, "hilctl: the emulator runs in realtime; the experiment takes real time\n");
  }
}

std::vector<TruthPoint> ExperimentSession::runController(const std::string& stem,
                                                         const std::vector<std::string>& args) {
  // The ground truth beside the controller's own log, for plots and checks.
  TruthRecorder truth(*session_, stem + "-truth.csv");
  std::vector<std::string> argv{bin_dir_ + "/hil-controller", "--drive", drive_endpoint_};
  argv.insert(argv.end(), curve_args_.begin(), curve_args_.end());
  argv.insert(argv.end(), args.begin(), args.end());
  const uint64_t start_step = session_->status().step;
  RunProgress progress(
      label_.value_or(RunLabel{0, 0, std::filesystem::path(stem).filename().string()}), stderr,
      isatty(STDERR_FILENO) != 0);
  label_.reset();
  ChildProcess controller = ChildProcess::start(argv, stem + ".log");
  std::optional<int> code;
  std::optional<uint64_t> cycles;
  for (;;) {
    const bool ended = (code = controller.wait(std::chrono::milliseconds(50))).has_value();
    truth.poll();
    if (!cycles) cycles = programCycles(stem + ".log");
    // Lockstep: one step per cycle (a few more before the program's first).
    if (cycles && !truth.points().empty() && (!ended || *code == 0)) {
      progress.update(truth.points().back().step - std::min(start_step, truth.points().back().step),
                      *cycles, RunProgress::Clock::now());
    }
    if (ended) break;
  }
  progress.finish();
  if (*code != 0) {
    std::ifstream log(stem + ".log");
    std::string last, line;
    while (std::getline(log, line)) last = line;
    throw std::runtime_error("hil-controller failed (exit " + std::to_string(*code) + "): " + last);
  }
  return truth.points();
}

}  // namespace hil::client
