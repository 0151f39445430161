#pragma once
// hilctl's verbs: each one a class with its options and its run, listed once in
// verbs.cpp (the table main() builds the command line from).
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "hil/session/session_client.h"

namespace hil::client {

// What every verb is given: the options before or after the verb.
struct GlobalOptions {
  std::string endpoint = "ipc:///tmp/hil-session";
  bool endpoint_given = false;  // --emulator on the command line
  bool json = false;
  int timeout_ms = 3000;
  std::string curve_key, server_key;
};

class Verb {
 public:
  virtual ~Verb() = default;
  virtual const char* name() const = 0;
  virtual const char* help() const = 0;
  virtual void options(CLI::App& sub) = 0;
  // The exit code; a failure throws (main prints it in one line and exits 1).
  virtual int run(const GlobalOptions& g) = 0;
};

// Every verb, in the order --help lists them.
std::vector<std::unique_ptr<Verb>> allVerbs();

// One line of JSON with --json, else the text.
void print(const GlobalOptions& g, const nlohmann::json& j, const std::string& text);
// A failure on stderr: {"error": {"code": CODE, "message": MESSAGE}} with --json, else
// "hilctl: MESSAGE".
void printError(const GlobalOptions& g, const std::string& code, const std::string& message);
// "key  value" lines of a JSON object.
std::string keyValueLines(const nlohmann::json& j);

// A session client to the daemon the options name.
class DaemonLink {
 public:
  explicit DaemonLink(const GlobalOptions& g);
  session::SessionClient& operator*() { return session_; }
  session::SessionClient* operator->() { return &session_; }

 private:
  zmq::context_t ctx_{1};
  session::SessionClient session_;
};

}  // namespace hil::client
