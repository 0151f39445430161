// hilctl: the command-line client of the emulator daemon's session channel, and the
// experiment runner. Every failure prints one line and exits non-zero.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "hil/session/session_client.h"
#include "hil/util/child_process.h"
#include "hil/version.h"
#include "hilctl/session_verbs.h"
#include "hilctl/verb.h"

#include <csignal>

namespace {

// One line for a failure (a JSON object with --json), the exit code: 1, or 128 + the
// stop signal that caused it.
int failed(const hil::client::GlobalOptions& g, const std::exception& e) {
  using hil::client::printError;
  if (const int sig = hil::stopSignal(); sig != 0) {
    // The wait the signal interrupted says only that (EINTR): not worth a word.
    const std::string what = e.what();
    const bool just_eintr = what.find("Interrupted system call") != std::string::npos;
    printError(g, "stopped",
               std::string("stopped by ") +
                   (sig == SIGINT    ? "SIGINT"
                    : sig == SIGTERM ? "SIGTERM"
                                     : "a signal") +
                   "; the daemons and controllers it started have ended" +
                   (just_eintr ? std::string() : " (" + what + ")"));
    return 128 + sig;
  }
  if (const auto* refused = dynamic_cast<const hil::session::SessionRefused*>(&e)) {
    printError(g, "refused",
               std::string("refused (") + hil::toString(refused->code()) + "): " + e.what());
  } else {
    printError(g, "failed", e.what());
  }
  return 1;
}

// The global options for a verb's --help: CLI11 lists only the verb's own.
std::string globalOptionsFooter(const CLI::App& app) {
  std::string text = "Global options (before or after the verb):";
  for (const CLI::Option* o : app.get_options()) {
    if (o == app.get_help_ptr()) continue;
    text += "\n  " + o->get_name(false, true) + "  " + o->get_description();
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using hil::client::GlobalOptions;
  CLI::App app{"hilctl: control and script the hil-arm emulator daemon"};
  app.set_version_flag("--version", std::string(hil::kVersion));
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
  const std::string exit_codes =
      "Exit codes: 0 done; 1 failed or refused (one line on stderr); 130 SIGINT, 143 SIGTERM "
      "(passed on to the daemons and controllers hilctl started, which it waits for); "
      "replay: 1 unless every frame is bit-identical, 3 a truncated recording without "
      "--allow-truncated; 100-114 a command-line error (CLI11's codes). With --json a failure "
      "is one object on stderr: {\"error\": {\"code\", \"message\"}}";
  app.footer(exit_codes);
  const std::string globals = globalOptionsFooter(app);
  for (const auto& [sub, verb] : commands) sub->footer(globals + "\n\n" + exit_codes);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0 as text; a command-line error with --json is an object.
    if (!g.json || e.get_exit_code() == 0) return app.exit(e);
    hil::client::printError(g, "usage", e.what());
    return e.get_exit_code();
  }
  g.endpoint_given = emulator->count() > 0;
  hil::forwardStopSignals();
  try {
    for (const auto& [sub, verb] : commands) {
      if (*sub) return verb->run(g);
    }
    return 2;
  } catch (const std::exception& e) {
    return failed(g, e);
  }
}
