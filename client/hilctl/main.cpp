// hilctl: the command-line client of the emulator daemon's session channel, and the
// experiment runner. Every failure prints one line and exits non-zero.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "hil/net/session_client.h"
#include "hil/util/child_process.h"
#include "hilctl/session_verbs.h"

namespace {

// One line for a failure, the exit code: 1, or 128 + the stop signal that caused it.
int failed(const std::exception& e) {
  if (const int sig = hil::stopSignal(); sig != 0) {
    std::fprintf(stderr,
                 "hilctl: stopped by signal %d; the daemons and controllers it started have "
                 "ended (%s)\n",
                 sig, e.what());
    return 128 + sig;
  }
  if (const auto* refused = dynamic_cast<const hil::net::SessionRefused*>(&e)) {
    std::fprintf(stderr, "hilctl: refused (%s): %s\n", hil::toString(refused->code()), e.what());
  } else {
    std::fprintf(stderr, "hilctl: %s\n", e.what());
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using hil::client::GlobalOptions;
  CLI::App app{"hilctl: control and script the hil-arm emulator daemon"};
  app.require_subcommand(1);
  app.fallthrough();  // --json, --emulator, --timeout-ms also after the verb
  GlobalOptions g;
  auto* emulator = app.add_option(
      "-e,--emulator", g.endpoint,
      "the daemon's session endpoint (experiment: without it, a private daemon is started)");
  emulator->capture_default_str();
  app.add_flag("--json", g.json, "print one JSON object");
  app.add_option("--timeout-ms", g.timeout_ms, "reply timeout")->capture_default_str();
  app.add_option("--curve-key", g.curve_key, "CURVE: your key pair (from hilctl keygen)")
      ->check(CLI::ExistingFile);
  app.add_option("--server-key", g.server_key, "CURVE: the daemon's public key (NAME.pub)")
      ->check(CLI::ExistingFile);
  const auto verbs = hil::client::allVerbs();
  std::vector<std::pair<CLI::App*, hil::client::Verb*>> commands;
  for (const auto& v : verbs) {
    CLI::App* sub = app.add_subcommand(v->name(), v->help());
    v->options(*sub);
    commands.emplace_back(sub, v.get());
  }
  app.footer(
      "Exit codes: 0 done; 1 failed or refused (one line on stderr); 130 SIGINT, 143 SIGTERM "
      "(passed on to the daemons and controllers hilctl started, which it waits for); "
      "replay: 1 unless every frame is bit-identical");
  CLI11_PARSE(app, argc, argv);
  g.endpoint_given = emulator->count() > 0;
  hil::forwardStopSignals();
  try {
    for (const auto& [sub, verb] : commands) {
      if (*sub) return verb->run(g);
    }
    return 2;
  } catch (const std::exception& e) {
    return failed(e);
  }
}
