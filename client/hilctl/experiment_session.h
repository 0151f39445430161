#pragma once
// What every experiment needs: an output folder, a daemon (the one named, or a private
// one that lives as long as this object), a session to it, and a way to run
// hil-controller for one case while paging the ground truth out of the daemon.
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "hil/session/session_client.h"
#include "hilctl/private_daemon.h"
#include "hilctl/run_progress.h"
#include "hilctl/truth_recorder.h"

namespace hil::client {

// What `hilctl experiment NAME` is given.
struct ExperimentOptions {
  std::string experiment_file;    // YAML: emulator config, controllers, cases, program
  std::string emulator_endpoint;  // a running daemon's session endpoint; empty: a private one
  std::string out_dir;            // controller logs, ground truth, summaries
  std::string bin_dir;            // where hil-emulator and hil-controller are
  bool quiet = false;
  int substeps = 0;        // a private daemon's plant substeps per period; 0 = the config's
  std::string curve_key;   // CURVE (a daemon off loopback): for the session and the
  std::string server_key;  // controllers the experiment runs
};

class ExperimentSession {
 public:
  // `opt.emulator_endpoint` empty: start a private daemon with `emulator_config`.
  ExperimentSession(const ExperimentOptions& opt, const std::string& emulator_config);

  session::SessionClient& session() { return *session_; }
  const std::string& outDir() const { return out_dir_; }
  bool quiet() const { return quiet_; }

  // What the next runController's progress line calls the run (else its log's name).
  void setCase(RunLabel label) { label_ = std::move(label); }
  // Runs hil-controller against the daemon's drive endpoint with `args`, its output in
  // `stem`.log, its progress on stderr. Returns the ground truth recorded from the start of the run
  // (also written to `stem`-truth.csv); throws with the controller's last words if it fails.
  std::vector<TruthPoint> runController(const std::string& stem,
                                        const std::vector<std::string>& args);

 private:
  std::string bin_dir_, out_dir_;
  bool quiet_;
  std::unique_ptr<PrivateDaemon> daemon_;
  zmq::context_t ctx_{1};
  std::unique_ptr<session::SessionClient> session_;
  std::string drive_endpoint_;
  std::vector<std::string> curve_args_;  // passed on to every hil-controller
  std::optional<RunLabel> label_;        // taken by the next run
};

}  // namespace hil::client
