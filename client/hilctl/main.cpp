// hilctl: the command-line client of the emulator daemon's session channel, and the
// experiment runner. Every failure prints one line and exits non-zero.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "hil/faults/fault_schedule_file.h"
#include "hil/net/curve_keys.h"
#include "hil/net/session_client.h"
#include "hil/util/child_process.h"
#include "hil/wire/fault_convert.h"
#include "hilctl/circle_experiment.h"
#include "hilctl/recording_tools.h"
#include "hilctl/stiffness_experiment.h"
#include "hilctl/tau_sweep_experiment.h"
#include "hilctl/tracker_calibration_run.h"

namespace {

using nlohmann::json;

const char* modeName(hil::v1::TimingMode m) {
  return m == hil::v1::TIMING_MODE_REALTIME ? "realtime" : "lockstep";
}

json errorsJson(const hil::v1::StatusReply& s) {
  json j = json::object();
  for (const auto& e : s.errors()) {
    j[hil::toString(static_cast<hil::ErrorCode>(e.code()))] = e.count();
  }
  return j;
}

json statusJson(const hil::v1::StatusReply& s) {
  return {{"robot", s.robot_name()},
          {"joints", s.joint_count()},
          {"timing_mode", modeName(s.timing_mode())},
          {"control_period_ns", s.control_period_ns()},
          {"drive_endpoint", s.drive_endpoint()},
          {"step", s.step()},
          {"emulator_time_ns", s.emulator_time_ns()},
          {"controller_connected", s.controller_connected()},
          {"controller_name", s.controller_name()},
          {"drives_enabled", s.drives_enabled()},
          {"payload_kg", s.payload_kg()},
          {"commands_applied", s.commands_applied()},
          {"commands_rejected", s.commands_rejected()},
          {"late_periods", s.late_periods()},
          {"watchdog_trips", s.watchdog_trips()},
          {"malformed_messages", s.malformed_messages()},
          {"dropped_feedback", s.dropped_feedback()},
          {"telemetry_endpoint", s.telemetry_endpoint()},
          {"recording", s.recording()},
          {"recording_path", s.recording_path()},
          {"emulator_config_path", s.emulator_config_path()},
          {"missed_periods", s.missed_periods()},
          {"commands_lost", s.commands_lost()},
          {"stale_deliveries", s.stale_deliveries()},
          {"command_success_rate", s.command_success_rate()},
          {"fault_word", s.fault_word()},
          {"faults_scheduled", s.faults_scheduled()},
          {"restarts", s.restarts()},
          {"errors", errorsJson(s)},
          {"auth_refused", s.auth_refused()}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hilctl: control and script the hil-arm emulator daemon"};
  app.require_subcommand(1);
  app.fallthrough();  // --json, --emulator, --timeout-ms also after the verb
  std::string endpoint = "ipc:///tmp/hil-session";
  bool as_json = false;
  int timeout_ms = 3000;
  app.add_option(
         "-e,--emulator", endpoint,
         "the daemon's session endpoint (experiment: without it, a private daemon is started)")
      ->capture_default_str();
  app.add_flag("--json", as_json, "print one JSON object");
  app.add_option("--timeout-ms", timeout_ms, "reply timeout")->capture_default_str();
  std::string curve_key, server_key;
  app.add_option("--curve-key", curve_key, "CURVE: your key pair (from hilctl keygen)")
      ->check(CLI::ExistingFile);
  app.add_option("--server-key", server_key, "CURVE: the daemon's public key (NAME.pub)")
      ->check(CLI::ExistingFile);

  auto* status = app.add_subcommand("status", "daemon status and counters");
  auto* reset = app.add_subcommand("reset", "put the arm at rest at a joint configuration");
  std::vector<double> reset_q;
  reset->add_option("--q", reset_q, "joint angles in rad (default: the configured home)")
      ->delimiter(',');
  auto* payload =
      app.add_subcommand("payload", "attach (mass > 0) or detach (0) the flange payload");
  double mass = 0.0;
  payload->add_option("mass_kg", mass, "payload mass in kg")->required();
  auto* truth = app.add_subcommand("truth", "ground truth now (for evaluation only)");
  auto* wrench =
      app.add_subcommand("wrench", "apply an external force at the flange (a reset removes it)");
  std::string shape = "constant";
  std::vector<double> force{0.0, 0.0, 0.0};
  double frequency = 0.0, duration = 0.0;
  wrench->add_option("--shape", shape, "none | constant | sinusoid | square (--csv: table)")
      ->check(CLI::IsMember({"none", "constant", "sinusoid", "square"}))
      ->capture_default_str();
  std::string wrench_csv;
  wrench
      ->add_option("--csv", wrench_csv,
                   "force against time from a CSV file: t_s,fx_n,fy_n,fz_n per line (a "
                   "header line allowed); linear between samples, the last one held")
      ->check(CLI::ExistingFile);
  wrench->add_option("--force", force, "amplitude in N, robot base frame: fx,fy,fz")
      ->delimiter(',')
      ->expected(3);
  wrench->add_option("--frequency", frequency, "Hz, for sinusoid and square");
  wrench->add_option("--duration", duration, "s, 0 = until replaced");
  auto* scenario = app.add_subcommand(
      "scenario", "load another emulated unit (an emulator config on the daemon's machine)");
  std::string scenario_path;
  scenario->add_option("emulator_config", scenario_path, "emulator YAML")->required();
  auto* faults = app.add_subcommand(
      "faults", "arm a fault schedule (YAML) from the next period on; --clear, --list");
  std::string faults_path;
  bool faults_clear = false, faults_list = false;
  faults->add_option("schedule", faults_path, "fault schedule YAML")->check(CLI::ExistingFile);
  faults->add_flag("--clear", faults_clear, "remove every scheduled fault");
  faults->add_flag("--list", faults_list, "print the fault catalogue and exit");
  auto* record = app.add_subcommand("record", "recordings: start, stop, export");
  record->require_subcommand(1);
  auto* record_start = record->add_subcommand("start", "record everything from now to a file");
  std::string record_path, csv_path;
  record_start->add_option("path", record_path, "file on the daemon's machine")->required();
  auto* record_stop = record->add_subcommand("stop", "stop and close the recording");
  auto* record_export = record->add_subcommand("export", "a recording's periods as CSV");
  record_export->add_option("recording", record_path, "recording file")
      ->required()
      ->check(CLI::ExistingFile);
  record_export->add_option("--csv", csv_path, "CSV file to write")->required();
  auto* keygen = app.add_subcommand(
      "keygen", "make a CURVE key pair: NAME.key (keep it) and NAME.pub (give it away)");
  std::string keygen_name;
  keygen->add_option("name", keygen_name, "file name without extension")->required();
  auto* replay = app.add_subcommand(
      "replay",
      "feed a lockstep recording's commands to a fresh daemon; exit 1 unless every "
      "feedback frame is bit-identical");
  replay->add_option("recording", record_path, "recording file")
      ->required()
      ->check(CLI::ExistingFile);
  std::string replay_dir;
  replay->add_option("--out", replay_dir, "folder for the replay daemon's log");
  auto* experiment = app.add_subcommand("experiment", "run a scripted experiment");
  std::string name;
  hil::client::ExperimentOptions eopt;
  experiment
      ->add_option("name", name, "experiment: circle | table1 | tau-sweep | calibrate | stiffness")
      ->required()
      ->check(CLI::IsMember({"circle", "table1", "tau-sweep", "calibrate", "stiffness"}));
  experiment->add_option("--file", eopt.experiment_file,
                         "experiment YAML (default: configs/experiments/NAME.yaml)");
  experiment->add_option("--out", eopt.out_dir,
                         "folder for controller logs (default: a temp folder)");
  bool no_plot = false;
  experiment->add_flag("--no-plot", no_plot, "skip the PNG plot (it needs python3-matplotlib)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (*faults && faults_list) {
      for (const auto& k : hil::faultCatalogue()) {
        std::printf("%-24s %s", k.name, k.what);
        for (int i = 0; i < k.param_count; ++i) {
          const auto& p = k.params[static_cast<size_t>(i)];
          std::printf("%s %s=%g [%g..%g]", i == 0 ? ";" : ",", p.name, p.fallback, p.lo, p.hi);
        }
        std::printf("\n");
      }
      return 0;
    }
    if (*experiment) {
      if (eopt.experiment_file.empty()) {
        eopt.experiment_file =
            std::string(HIL_SOURCE_DIR) + "/configs/experiments/" + name + ".yaml";
      }
      // An explicit --emulator means "that daemon"; without it hilctl starts its own.
      if (app.get_option("--emulator")->count() > 0) eopt.emulator_endpoint = endpoint;
      eopt.bin_dir = hil::executableDir();
      eopt.curve_key = curve_key;
      eopt.server_key = server_key;
      eopt.quiet = as_json;
      std::string text, json_text, out_dir;
      if (name == "calibrate") {
        const auto r = hil::client::runCalibrateExperiment(eopt);
        text = hil::client::formatCalibration(r);
        json_text = hil::client::formatCalibrationJson(r);
        out_dir = std::filesystem::path(r.file).parent_path().string();
      } else if (name == "stiffness") {
        const auto r = hil::client::runStiffnessExperiment(eopt);
        text = hil::client::formatStiffnessTable(r);
        json_text = hil::client::formatStiffnessJson(r);
        out_dir = r.out_dir;
      } else if (name == "tau-sweep") {
        const auto r = hil::client::runTauSweep(eopt);
        text = hil::client::formatTauSweepTable(r);
        json_text = hil::client::formatTauSweepJson(r);
        out_dir = r.out_dir;
      } else {
        const auto r = hil::client::runCircleExperiment(eopt);
        text = hil::client::formatTable(r);
        json_text = hil::client::formatJson(r);
        out_dir = r.out_dir;
      }
      // The result beside its logs, and its plot from it (matplotlib, Debian's python3).
      const std::string result = out_dir + "/result.json";
      std::ofstream(result) << json_text << "\n";
      std::string plot;
      if (!no_plot && name != "calibrate") {
        plot = out_dir + "/" + name + ".png";
        hil::ChildProcess p = hil::ChildProcess::start(
            {"/usr/bin/python3", std::string(HIL_SOURCE_DIR) + "/client/python/plot_experiment.py",
             name, result, plot},
            out_dir + "/plot.log");
        const int code = p.wait(std::chrono::minutes(2)).value_or(-1);
        if (code != 0) {
          std::printf("%s\n", as_json ? json_text.c_str() : text.c_str());
          throw std::runtime_error("plotting failed (exit " + std::to_string(code) + "), see " +
                                   out_dir + "/plot.log; the results are in " + result);
        }
      }
      if (as_json) {
        std::printf("%s\n", json_text.c_str());
      } else {
        std::printf("%s%s", text.c_str(), plot.empty() ? "" : ("plot: " + plot + "\n").c_str());
      }
      return 0;
    }
    if (*record_export) {
      const auto r = hil::client::exportCsv(record_path, csv_path);
      const json j{{"periods", r.periods},
                   {"drive_events", r.drive_events},
                   {"session_events", r.session_events},
                   {"truncated", r.truncated},
                   {"csv", csv_path}};
      std::printf("%s\n", as_json
                              ? j.dump().c_str()
                              : ("exported " + std::to_string(r.periods) + " periods to " +
                                 csv_path + (r.truncated ? " (the recording's tail was cut)" : ""))
                                    .c_str());
      return 0;
    }
    if (*replay) {
      if (replay_dir.empty()) {
        replay_dir = (std::filesystem::temp_directory_path() /
                      ("hilctl-replay-" + std::to_string(::getpid())))
                         .string();
      }
      const auto r = hil::client::replay(record_path, hil::executableDir(), replay_dir);
      const json j{{"periods", r.periods},
                   {"identical", r.identical},
                   {"bit_identical", r.ok()},
                   {"first_mismatch", r.first_mismatch},
                   {"first_mismatch_sequence", r.first_mismatch_sequence},
                   {"skipped_before_reset", r.skipped_before_reset},
                   {"truncated", r.truncated}};
      if (as_json) {
        std::printf("%s\n", j.dump().c_str());
      } else if (r.ok()) {
        std::printf("replay: %llu of %llu feedback frames bit-identical\n",
                    static_cast<unsigned long long>(r.identical),
                    static_cast<unsigned long long>(r.periods));
      } else {
        std::printf(
            "replay: %llu of %llu feedback frames bit-identical; first difference at "
            "period %llu: %s\n",
            static_cast<unsigned long long>(r.identical),
            static_cast<unsigned long long>(r.periods),
            static_cast<unsigned long long>(r.first_mismatch_sequence),
            r.periods == 0 ? "no reset before the drive traffic (start recording, then "
                             "reset: a replay starts from the state a reset defines)"
                           : r.first_mismatch.c_str());
      }
      return r.ok() ? 0 : 1;
    }
    if (*keygen) {
      const auto k = hil::net::generateCurveKeyPair();
      hil::net::writeCurveKeyFiles(keygen_name, k);
      std::printf("%s\n", as_json ? json{{"key_file", keygen_name + ".key"},
                                         {"public_file", keygen_name + ".pub"},
                                         {"public", k.public_z85}}
                                        .dump()
                                        .c_str()
                                  : ("wrote " + keygen_name + ".key (secret, 0600) and " +
                                     keygen_name + ".pub (public: " + k.public_z85 + ")")
                                        .c_str());
      return 0;
    }
    zmq::context_t ctx(1);
    hil::net::SessionClient session(ctx, endpoint, std::chrono::milliseconds(timeout_ms),
                                    hil::net::curveClient(curve_key, server_key));
    if (*scenario) {
      hil::v1::SessionRequest req;
      req.mutable_load_scenario()->set_emulator_config_path(
          std::filesystem::absolute(scenario_path).string());
      const auto rep = session.call(req).scenario();
      const json j{{"emulator_config_path", rep.emulator_config_path()},
                   {"robot", rep.robot_name()},
                   {"joints", rep.joint_count()}};
      std::printf("%s\n", as_json ? j.dump().c_str() : ("scenario " + j.dump()).c_str());
      return 0;
    }
    if (*record_start || *record_stop) {
      hil::v1::SessionRequest req;
      if (*record_start) {
        req.mutable_start_recording()->set_path(std::filesystem::absolute(record_path).string());
      } else {
        req.mutable_stop_recording();
      }
      const auto rep = session.call(req).recording();
      const json j{{"recording", rep.recording()},
                   {"path", rep.path()},
                   {"entries", rep.entries()},
                   {"bytes", rep.bytes()}};
      std::printf("%s\n", as_json ? j.dump().c_str() : ("recording " + j.dump()).c_str());
      return 0;
    }
    if (*status) {
      const auto s = session.status();
      if (as_json) {
        std::printf("%s\n", statusJson(s).dump().c_str());
      } else {
        const json j = statusJson(s);  // items() does not keep a temporary alive
        for (const auto& [k, v] : j.items()) std::printf("%-20s %s\n", k.c_str(), v.dump().c_str());
      }
    } else if (*reset) {
      hil::v1::SessionRequest req;
      for (double q : reset_q) req.mutable_reset()->add_joint_position_rad(q);
      if (reset_q.empty()) req.mutable_reset();
      const auto rep = session.call(req).reset();
      const std::vector<double> q(rep.joint_position_rad().begin(), rep.joint_position_rad().end());
      std::printf("%s\n", as_json ? json{{"joint_position_rad", q}}.dump().c_str()
                                  : ("reset to " + json(q).dump() + " rad").c_str());
    } else if (*faults) {
      if (faults_path.empty() == !faults_clear) {
        throw std::runtime_error("faults: give a schedule file or --clear (or --list)");
      }
      const hil::FaultScheduleText text =
          faults_clear ? hil::FaultScheduleText{} : hil::loadFaultSchedule(faults_path);
      hil::v1::SessionRequest req;
      hil::toProto(text, req.mutable_set_fault_schedule());
      const auto rep = session.call(req).fault_schedule();
      std::printf("%s\n", as_json
                              ? json{{"scheduled", rep.scheduled()}}.dump().c_str()
                              : (std::to_string(rep.scheduled()) + " faults scheduled").c_str());
    } else if (*payload) {
      const auto rep = session.setPayload(mass);
      std::printf("%s\n", as_json ? json{{"payload_kg", rep.mass_kg()}}.dump().c_str()
                                  : ("payload " + std::to_string(rep.mass_kg()) + " kg").c_str());
    } else if (*wrench) {
      hil::v1::WrenchProfile p;
      p.set_shape(shape == "none"       ? hil::v1::WrenchProfile::SHAPE_NONE
                  : shape == "constant" ? hil::v1::WrenchProfile::SHAPE_CONSTANT
                  : shape == "sinusoid" ? hil::v1::WrenchProfile::SHAPE_SINUSOID
                                        : hil::v1::WrenchProfile::SHAPE_SQUARE);
      p.mutable_force_n()->set_x(force[0]);
      p.mutable_force_n()->set_y(force[1]);
      p.mutable_force_n()->set_z(force[2]);
      p.set_frequency_hz(frequency);
      p.set_duration_s(duration);
      if (!wrench_csv.empty()) {
        p.set_shape(hil::v1::WrenchProfile::SHAPE_TABLE);
        shape = "table";
        std::ifstream in(wrench_csv);
        std::string line;
        for (int n = 1; std::getline(in, line); ++n) {
          if (line.empty() || line[0] == '#') continue;
          std::array<double, 4> v{};
          char* end = line.data();
          bool ok = true;
          for (size_t i = 0; i < 4 && ok; ++i) {
            char* start = end + (i > 0 && *end == ',' ? 1 : 0);
            v[i] = std::strtod(start, &end);
            ok = end != start;
          }
          if (!ok) {
            if (n == 1) continue;  // a header
            throw std::runtime_error(wrench_csv + ":" + std::to_string(n) +
                                     ": expected t_s,fx_n,fy_n,fz_n");
          }
          auto* s = p.add_table();
          s->set_t_s(v[0]);
          s->mutable_force_n()->set_x(v[1]);
          s->mutable_force_n()->set_y(v[2]);
          s->mutable_force_n()->set_z(v[3]);
        }
      }
      const auto rep = session.setWrench(p);
      const json j{{"shape", shape},
                   {"force_n", force},
                   {"frequency_hz", frequency},
                   {"start_time_ns", rep.profile().start_time_ns()},
                   {"duration_s", duration}};
      std::printf("%s\n", as_json ? j.dump().c_str() : ("wrench " + j.dump()).c_str());
    } else if (*truth) {
      const auto rep = session.groundTruth(false, 0, 1);
      if (rep.samples_size() != 1) throw std::runtime_error("the daemon returned no ground truth");
      const auto& s = rep.samples(0);
      const json j{
          {"step", s.step()},
          {"time_ns", s.time_ns()},
          {"link_position_rad",
           std::vector<double>(s.link_position_rad().begin(), s.link_position_rad().end())},
          {"motor_position_rad",
           std::vector<double>(s.motor_position_rad().begin(), s.motor_position_rad().end())},
          {"flange_position_m",
           {s.flange_position_m().x(), s.flange_position_m().y(), s.flange_position_m().z()}}};
      if (as_json) {
        std::printf("%s\n", j.dump().c_str());
      } else {
        for (const auto& [k, v] : j.items()) std::printf("%-20s %s\n", k.c_str(), v.dump().c_str());
      }
    }
    return 0;
  } catch (const hil::net::SessionRefused& e) {
    std::fprintf(stderr, "hilctl: refused (%s): %s\n", hil::toString(e.code()), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilctl: %s\n", e.what());
    return 1;
  }
}
