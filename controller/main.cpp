// hil-controller: a robot-arm controller that talks to a drive interface only (the
// emulator or a hardware bridge), over the drive protocol. No Bullet, no ground truth.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "hil/ctl/run/controller_run.h"
#include "hil/util/data_dir.h"
#include "hil/version.h"
#include "hil_arm/stop_signals.h"

namespace {
constexpr const char* kDefaultConfig = "configs/controller/dobdpf_conventional.yaml";
constexpr const char* kExitCodes =
    "Exit codes:\n"
    "  0    the program ran to its end\n"
    "  1    stopped (fault word, lost feedback, supervisor limit) or refused (config,\n"
    "       program, handshake): drives disabled, Goodbye sent, the reason on stderr\n"
    "  3    the log or the summary could not be written (a full disk, an I/O error): the\n"
    "       run stopped there, drives disabled, Goodbye sent; stderr names the file and\n"
    "       the error (and carries the summary instead)\n"
    "  130  SIGINT, 143 SIGTERM: drives disabled, Goodbye sent, log and summary written\n"
    "  other  a bad command line (CLI11's codes)";
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-controller: runs a program on a robot arm through its drive interface"};
  app.set_version_flag("--version", std::string(hil::kVersion));
  hil::ctl::RunOptions opt;
  app.add_option("--drive", opt.drive_endpoint, "drive endpoint, e.g. ipc:///tmp/hil-drive")
      ->required();
  app.add_option("-c,--config", opt.config_path,
                 hil::withDefaultHelp("controller YAML (model, law, gains)", kDefaultConfig));
  app.add_option("-p,--program", opt.program_path, "program YAML (segments)")->required();
  app.add_option("--log", opt.log_csv, "write a per-cycle CSV log here");
  app.add_option("--max-size", opt.log_limits.max_bytes,
                 "the log in parts of at most this size (bytes, or with a unit: 100MB, 1GiB): "
                 "LOG, LOG.1, LOG.2, ..., each with the header")
      ->transform(CLI::AsSizeValue(true));
  app.add_option("--rotate", opt.log_limits.rotate,
                 "with --max-size: keep only the newest N parts of the log")
      ->check(CLI::Range(1u, 1000000u));
  app.add_option("--summary", opt.summary_json, "write a JSON summary (tagged windows) here");
  app.add_option("--name", opt.name,
                 "name shown to the drive interface (default: hil-controller@HOST:PID)");
  app.add_option("--set", opt.config_settings,
                 "KEY=VALUE over the controller config's KEY, repeatable: a law's options in its "
                 "own block (dob.dpf_tau_s=0.02, tracker.calibration=FILE from `hilctl "
                 "experiment calibrate`), a list's item by its index (joints.1.kp=30); VALUE is "
                 "YAML as in the file, a relative path found as the file's; a block another law "
                 "reads is ignored with a warning")
      ->allow_extra_args(false);
  app.add_option("--curve-key", opt.curve_key, "this controller's CURVE key pair (hilctl keygen)")
      ->check(CLI::ExistingFile);
  app.add_option("--server-key", opt.server_key, "the drive interface's public key (NAME.pub)")
      ->check(CLI::ExistingFile);
  app.add_flag("--rt-priority", opt.realtime_priority,
               "SCHED_FIFO and mlockall (root, or CAP_SYS_NICE and CAP_IPC_LOCK), so that a loaded "
               "machine does not delay the commands a realtime drive interface's watchdog counts; "
               "each that is not allowed is one warning");
  app.add_flag("--fault-reset", opt.fault_reset,
               "clear faults the drive interface has latched (watchdog, drive fault, a released "
               "e-stop) before starting; without it a latched fault stops the run");
  app.footer(kExitCodes);
  CLI11_PARSE(app, argc, argv);
  hil_arm::StopSignals stop_signals;  // for the whole run: a signal stops it as a normal end
  try {
    if (opt.config_path.empty()) opt.config_path = hil::dataPath(kDefaultConfig);
    return hil::ctl::runController(opt);
  } catch (const std::exception& e) {
    if (const int sig = hil_arm::StopSignals::received(); sig != 0) {
      std::fprintf(stderr,
                   "hil-controller: stopped by signal %d%s: drives disabled, lease released "
                   "(%s); exit %d\n",
                   sig, hil::ctl::programStarted() ? "" : " before the program ran", e.what(),
                   hil_arm::StopSignals::exitCode(sig));
      return hil_arm::StopSignals::exitCode(sig);
    }
    std::fprintf(stderr, "hil-controller: %s\n", e.what());
    return 1;
  }
}
