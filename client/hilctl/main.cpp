// hilctl: the command-line client of the emulator daemon's session channel, and the
// experiment runner. Every failure prints one line and exits non-zero.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "hil/net/session_client.h"
#include "hilctl/session_verbs.h"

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
  CLI11_PARSE(app, argc, argv);
  g.endpoint_given = emulator->count() > 0;
  try {
    for (const auto& [sub, verb] : commands) {
      if (*sub) return verb->run(g);
    }
    return 2;
  } catch (const hil::net::SessionRefused& e) {
    std::fprintf(stderr, "hilctl: refused (%s): %s\n", hil::toString(e.code()), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilctl: %s\n", e.what());
    return 1;
  }
}
