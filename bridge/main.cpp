// hil-bridge: serves the drive protocol from real drives behind a DAQ board (Comedi), or
// from the fake back end's simple plant, so that the controller binary that ran against
// hil-emulator runs the arm unchanged.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "hil/bridge/bridge_loop.h"
#include "hil/bridge/channel_check.h"
#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/comedi_backend.h"
#include "hil/bridge/io/fake_backend.h"
#include "hil/util/stop_signal_thread.h"
#include "hil/version.h"

namespace {
const char* const kExitCodes =
    "Exit codes: 0 stopped by SIGTERM or SIGINT (outputs at 0 V, enable off, brakes on), or "
    "--check passed; 1 --check found a failed read or the e-stop pressed; 2 refused at start "
    "(a config error naming file and key, the board or a channel, an endpoint in use or off "
    "loopback without CURVE)";

std::atomic<bool> g_stop{false};

std::unique_ptr<hil::bridge::IoBackend> openBackend(const hil::bridge::BridgeConfig& config) {
  if (config.backend == hil::bridge::BackendKind::kFake) {
    return std::make_unique<hil::bridge::FakeBackend>(config);
  }
  return std::make_unique<hil::bridge::ComediBackend>(config);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-bridge: the drive protocol served from a DAQ board (Comedi) or a fake plant"};
  app.set_version_flag("--version", std::string(hil::kVersion));
  hil::bridge::BridgeOptions opt;
  std::string config_path;
  bool check = false, no_rt = false;
  int check_periods = 500;
  app.add_option("config", config_path, "bridge YAML (configs/bridge/example.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option(
         "--drive", opt.drive_endpoint,
         "drive channel endpoint (ZeroMQ ROUTER: ipc://, tcp://; or shm://NAME, co-located)")
      ->capture_default_str();
  app.add_option("--session", opt.session_endpoint,
                 "session endpoint for hilctl status and watch (default: the config's "
                 "session_endpoint, ipc:///tmp/hil-bridge-session)");
  app.add_flag("--check", check,
               "write the safe state, read every encoder and the e-stop, report, exit");
  app.add_option("--check-periods", check_periods, "periods the check reads over")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_flag("--no-rt-priority", no_rt, "do not ask for SCHED_FIFO and mlockall");
  app.add_option("--curve-key", opt.access.curve_key_path,
                 "this bridge's CURVE key pair (hilctl keygen); required off loopback")
      ->check(CLI::ExistingFile);
  app.add_option("--allow", opt.access.allow_path,
                 "allow-list of client public keys (one per line); others are refused")
      ->check(CLI::ExistingFile);
  app.footer(kExitCodes);
  CLI11_PARSE(app, argc, argv);
  opt.realtime_priority = !no_rt;

  hil::stopOnSignalsInOneThread(g_stop);
  try {
    const hil::bridge::BridgeConfig config = hil::bridge::loadBridgeConfig(config_path);
    const std::unique_ptr<hil::bridge::IoBackend> io = openBackend(config);
    if (check) return hil::bridge::checkChannels(config, *io, check_periods, stdout);
    return hil::bridge::runBridge(config, *io, opt, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-bridge: %s\n", e.what());
    return 2;
  }
}
