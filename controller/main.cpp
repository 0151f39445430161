// hil-controller: a robot-arm controller that talks to a drive interface only (the
// emulator or a hardware bridge), over the drive protocol. No Bullet, no ground truth.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "hil/ctl/run/controller_run.h"

int main(int argc, char** argv) {
  CLI::App app{"hil-controller: runs a program on a robot arm through its drive interface"};
  hil::ctl::RunOptions opt;
  opt.config_path = std::string(HIL_SOURCE_DIR) + "/configs/controller/dobdpf_conventional.yaml";
  app.add_option("--drive", opt.drive_endpoint, "drive endpoint, e.g. ipc:///tmp/hil-drive")
      ->required();
  app.add_option("-c,--config", opt.config_path, "controller YAML (model, law, gains)")
      ->capture_default_str();
  app.add_option("-p,--program", opt.program_path, "program YAML (segments)")->required();
  app.add_option("--log", opt.log_csv, "write a per-cycle CSV log here");
  app.add_option("--summary", opt.summary_json, "write a JSON summary (tagged windows) here");
  app.add_option("--name", opt.name, "name shown to the drive interface")->capture_default_str();
  app.add_option("--dpf-tau", opt.dpf_tau_s,
                 "override the DPF time constant (s) of a dob-dpf config")
      ->check(CLI::Range(1e-4, 1e3));
  app.add_option("--tracker-calibration", opt.tracker_calibration,
                 "tracker HTMs (from `hilctl experiment calibrate`) for the tracker-fed laws")
      ->check(CLI::ExistingFile);
  app.add_option("--curve-key", opt.curve_key, "this controller's CURVE key pair (hilctl keygen)")
      ->check(CLI::ExistingFile);
  app.add_option("--server-key", opt.server_key, "the drive interface's public key (NAME.pub)")
      ->check(CLI::ExistingFile);
  app.add_flag("--fault-reset", opt.fault_reset,
               "clear faults the drive interface has latched (watchdog, drive fault, a released "
               "e-stop) before starting; without it a latched fault stops the run");
  CLI11_PARSE(app, argc, argv);
  try {
    return hil::ctl::runController(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-controller: %s\n", e.what());
    return 1;
  }
}
