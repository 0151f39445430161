// hil-emulator: the plant emulator daemon. It poses as the drive interface of a robot
// arm and serves a drive channel and a session channel until SIGTERM.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <zmq.hpp>

#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/daemon.h"
#include "hil/session/session_client.h"
#include "hil/util/data_dir.h"
#include "hil/util/stop_signal_thread.h"
#include "hil/version.h"

namespace {
const char* const kExitCodes =
    "Exit codes: 0 stopped by SIGTERM or SIGINT (a recording closed complete, its own socket "
    "files removed); 2 refused at start (a config or key file, an endpoint off loopback "
    "without CURVE, an endpoint in use: the message names it and its holder); 3 a daemon "
    "already answers on the session endpoint";

std::atomic<bool> g_stop{false};

// Refuses to start over a daemon that is already serving the same session endpoint.
bool sessionEndpointAnswers(const std::string& endpoint) {
  try {
    zmq::context_t ctx(1);
    hil::session::SessionClient c(ctx, endpoint, std::chrono::milliseconds(300));
    c.status();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}
constexpr const char* kDefaultConfig = "configs/emulator/dobdpf.yaml";

// The command line: every option of the daemon (--help lists them with their defaults).
void addOptions(CLI::App& app, hil::emu::DaemonOptions& opt, std::string& mode) {
  app.add_option(
      "-c,--config", opt.config_path,
      hil::withDefaultHelp("emulator YAML (robot URDF, drives, sensors)", kDefaultConfig));
  app.add_option(
         "--drive", opt.drive_endpoint,
         "drive channel endpoint (ZeroMQ ROUTER: ipc://, tcp://; or shm://NAME, co-located)")
      ->capture_default_str();
  app.add_option("--session", opt.session_endpoint, "session channel endpoint (ZeroMQ ROUTER)")
      ->capture_default_str();
  app.add_option("--telemetry", opt.telemetry_endpoint,
                 "telemetry endpoint (ZeroMQ PUB, one PeriodRecord per period; '' for none)")
      ->capture_default_str();
  app.add_option("--telemetry-batch", opt.telemetry_batch,
                 "periods per telemetry message (fewer wake-ups for observers)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--record", opt.record_path, "record from the start to this file");
  app.add_option("--max-size", opt.record_limits.max_part_bytes,
                 "--record: a part ends at this size (bytes; 64MB, 1GB...; 0: no limit)")
      ->transform(CLI::AsSizeValue(true));  // kB = 1000, KiB = 1024, as everywhere
  app.add_flag("--rotate", opt.record_limits.rotate,
               "--record: at --max-size go on in a new part (run.1.hilrec, ...) instead of "
               "stopping");
  app.add_option("--keep-parts", opt.record_limits.keep_parts,
                 "--rotate: keep only the newest N parts (0: all)");
  app.add_option("--timing", mode, "override timing.mode of the config")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_flag("--rt-priority", opt.realtime_priority, "realtime: SCHED_FIFO and mlockall");
  app.add_option("--watchdog-periods", opt.watchdog_override,
                 "override watchdog_periods of the config")
      ->check(CLI::Range(1, 100000));
  app.add_option("--substeps", opt.substeps_override,
                 "override timing.substeps of the config (plant substeps per control period)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--faults", opt.faults_path,
                 "a fault schedule (YAML, see hilctl faults --list) armed at every reset")
      ->check(CLI::ExistingFile);
  app.add_option("--curve-key", opt.curve_key_path,
                 "this daemon's CURVE key pair (hilctl keygen); required off loopback")
      ->check(CLI::ExistingFile);
  app.add_option("--allow", opt.allow_path,
                 "allow-list of client public keys (one per line); others are refused")
      ->check(CLI::ExistingFile);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-emulator: hardware-in-the-loop plant emulator daemon for robot arms"};
  app.set_version_flag("--version", std::string(hil::kVersion));
  hil::emu::DaemonOptions opt;
  std::string mode;
  addOptions(app, opt, mode);
  app.footer(kExitCodes);
  CLI11_PARSE(app, argc, argv);

  hil::stopOnSignalsInOneThread(g_stop);
  try {
    if (opt.config_path.empty()) opt.config_path = hil::dataPath(kDefaultConfig);
    if (const char* v = std::getenv("HIL_TEST_RECORDING_FAIL_AFTER_BYTES")) {
      opt.record_fail_after_bytes = std::strtoull(v, nullptr, 10);
    }
    if (mode == "lockstep") opt.timing_override = hil::TimingMode::kLockstep;
    if (mode == "realtime") opt.timing_override = hil::TimingMode::kRealtime;
    hil::emu::checkAccessControl(opt);
    const hil::emu::EmulatorConfig config =
        hil::emu::applyOverrides(hil::emu::loadEmulatorConfig(opt.config_path), opt);
    if (sessionEndpointAnswers(opt.session_endpoint)) {
      std::fprintf(stderr, "hil-emulator: a daemon already serves %s\n",
                   opt.session_endpoint.c_str());
      return 3;
    }
    return hil::emu::runDaemon(config, opt, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-emulator: %s\n", e.what());
    return 2;
  }
}
