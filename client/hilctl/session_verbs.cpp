// The verbs that talk to a running daemon's session channel.
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hil/faults/fault_schedule_file.h"
#include "hil/net/curve_keys.h"
#include "hil/session/fault_convert.h"
#include "hilctl/session_verbs.h"

namespace hil::client {
namespace {

// Protobuf's JSON printer writes 64-bit integers as strings (JavaScript's doubles cannot
// hold them all); counters read better, and compute in jq, as numbers.
void integersAsNumbers(const google::protobuf::Descriptor& d, nlohmann::json& j) {
  using FD = google::protobuf::FieldDescriptor;
  for (int i = 0; i < d.field_count(); ++i) {
    const FD& f = *d.field(i);
    if (!j.contains(f.name())) continue;
    nlohmann::json& v = j[f.name()];
    const auto fix = [&](nlohmann::json& x) {
      if (f.cpp_type() == FD::CPPTYPE_MESSAGE) integersAsNumbers(*f.message_type(), x);
      if (f.cpp_type() == FD::CPPTYPE_INT64 && x.is_string()) x = std::stoll(x.get<std::string>());
      if (f.cpp_type() == FD::CPPTYPE_UINT64 && x.is_string())
        x = std::stoull(x.get<std::string>());
    };
    if (v.is_array()) {
      for (auto& x : v) fix(x);
    } else {
      fix(v);
    }
  }
}

nlohmann::json jsonOf(const google::protobuf::Message& m) {
  std::string text;
  google::protobuf::util::JsonPrintOptions o;
  o.always_print_primitive_fields = true;
  o.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &text, o);
  nlohmann::json j = nlohmann::json::parse(text);
  integersAsNumbers(*m.GetDescriptor(), j);
  return j;
}

// The daemon's own reply (the field list is the proto's).
class StatusVerb : public Verb {
 public:
  const char* name() const override { return "status"; }
  const char* help() const override {
    return "a daemon's status and counters (hil-emulator or hil-bridge)";
  }
  void options(CLI::App&) override {}
  int run(const GlobalOptions& g) override {
    DaemonLink d(g);
    v3::SessionRequest req;
    req.mutable_status();
    const nlohmann::json j = jsonOf(d->call(req).status());
    print(g, j, keyValueLines(j));
    return 0;
  }
};

class ResetVerb : public Verb {
 public:
  const char* name() const override { return "reset"; }
  const char* help() const override { return "put the arm at rest at a joint configuration"; }
  void options(CLI::App& s) override {
    s.add_option("--q", q_, "joint angles in rad (default: the configured home)")->delimiter(',');
  }
  int run(const GlobalOptions& g) override {
    const std::vector<double> q = DaemonLink(g)->reset(q_);
    print(g, {{"joint_position_rad", q}}, "reset to " + nlohmann::json(q).dump() + " rad");
    return 0;
  }

 private:
  std::vector<double> q_;
};

class PayloadVerb : public Verb {
 public:
  const char* name() const override { return "payload"; }
  const char* help() const override { return "attach (mass > 0) or detach (0) the flange payload"; }
  void options(CLI::App& s) override {
    s.add_option("mass_kg", mass_, "payload mass in kg")->required();
  }
  int run(const GlobalOptions& g) override {
    const double m = DaemonLink(g)->setPayload(mass_);
    print(g, {{"payload_kg", m}}, "payload " + std::to_string(m) + " kg");
    return 0;
  }

 private:
  double mass_ = 0.0;
};

class TruthVerb : public Verb {
 public:
  const char* name() const override { return "truth"; }
  const char* help() const override { return "ground truth now (for evaluation only)"; }
  void options(CLI::App&) override {}
  int run(const GlobalOptions& g) override {
    const TruthPage page = DaemonLink(g)->groundTruth(false, 0, 1);
    if (page.samples.size() != 1) throw std::runtime_error("the daemon returned no ground truth");
    const TruthState& s = page.samples[0];
    const Eigen::Vector3d& f = s.flange_position_m;
    const nlohmann::json j{{"step", s.step},
                           {"time_ns", s.time_ns},
                           {"link_position_rad", s.link_position_rad},
                           {"motor_position_rad", s.motor_position_rad},
                           {"flange_position_m", {f.x(), f.y(), f.z()}}};
    print(g, j, keyValueLines(j));
    return 0;
  }
};

class ScenarioVerb : public Verb {
 public:
  const char* name() const override { return "scenario"; }
  const char* help() const override {
    return "load another emulated unit (an emulator config on the daemon's machine)";
  }
  void options(CLI::App& s) override {
    s.add_option("emulator_config", path_, "emulator YAML")->required();
  }
  int run(const GlobalOptions& g) override {
    const ScenarioInfo s = DaemonLink(g)->loadScenario(std::filesystem::absolute(path_).string());
    const nlohmann::json j{
        {"emulator_config_path", s.emulator_config_path}, {"robot", s.robot}, {"joints", s.joints}};
    print(g, j,
          "scenario " + s.emulator_config_path + ": " + s.robot + ", " + std::to_string(s.joints) +
              " joints");
    return 0;
  }

 private:
  std::string path_;
};

// Faults a schedule set now can no longer fire: triggered by emulated time, once, with
// their whole window before `now_ns` (the time runs from the last reset).
size_t faultsInThePast(const FaultScheduleText& text, int64_t now_ns) {
  return static_cast<size_t>(
      std::count_if(text.faults.begin(), text.faults.end(), [now_ns](const FaultSpecText& f) {
        return f.at_sequence == 0 && f.period_s <= 0.0 &&
               f.at_time_ns + static_cast<int64_t>(f.duration_s * 1e9) < now_ns;
      }));
}

class FaultsVerb : public Verb {
 public:
  const char* name() const override { return "faults"; }
  const char* help() const override {
    return "arm a fault schedule (YAML) from the next period on; --clear, --list";
  }
  void options(CLI::App& s) override {
    s.add_option("schedule", path_, "fault schedule YAML")->check(CLI::ExistingFile);
    s.add_flag("--clear", clear_, "remove every scheduled fault");
    s.add_flag("--list", list_, "print the fault catalogue and exit");
  }
  int run(const GlobalOptions& g) override {
    if (list_) return listCatalogue(g);
    if (path_.empty() == !clear_) {
      throw std::runtime_error("faults: give a schedule file or --clear (or --list)");
    }
    const FaultScheduleText text = clear_ ? FaultScheduleText{} : loadFaultSchedule(path_);
    v3::SessionRequest req;
    toProto(text, req.mutable_set_fault_schedule());
    DaemonLink daemon(g);
    const uint32_t n = daemon->call(req).fault_schedule().scheduled();
    const int64_t now_ns = daemon->status().emulator_time_ns;
    const size_t past = faultsInThePast(text, now_ns);
    if (past > 0) {
      std::fprintf(stderr,
                   "hilctl: warning: %zu of the %u faults lie before the emulated time, %.3f s, "
                   "and will not fire; `hilctl reset` starts the time at 0 and re-arms the "
                   "schedule (or shift their at_s past now)\n",
                   past, n, static_cast<double>(now_ns) * 1e-9);
    }
    print(g,
          {{"scheduled", n},
           {"in_the_past", past},
           {"emulator_time_s", static_cast<double>(now_ns) * 1e-9}},
          std::to_string(n) + " faults scheduled" +
              (past > 0 ? ", " + std::to_string(past) + " of them in the past" : ""));
    return 0;
  }

 private:
  // The catalogue: one line per kind, or {"faults": [{name, what, params: [...]}]}.
  static int listCatalogue(const GlobalOptions& g) {
    nlohmann::json kinds = nlohmann::json::array();
    std::string text;
    char part[256];
    for (const auto& k : faultCatalogue()) {
      nlohmann::json params = nlohmann::json::array();
      std::snprintf(part, sizeof part, "%-24s %s", k.name, k.what);
      text += part;
      for (int i = 0; i < k.param_count; ++i) {
        const auto& p = k.params[static_cast<size_t>(i)];
        params.push_back({{"name", p.name},
                          {"default", p.fallback},
                          {"min", p.lo},
                          {"max", p.hi},
                          {"integer", p.integer}});
        std::snprintf(part, sizeof part, "%s %s=%g [%g..%g]", i == 0 ? ";" : ",", p.name,
                      p.fallback, p.lo, p.hi);
        text += part;
      }
      text += "\n";
      kinds.push_back({{"name", k.name}, {"what", k.what}, {"params", params}});
    }
    if (!text.empty()) text.pop_back();
    print(g, {{"faults", kinds}}, text);
    return 0;
  }
  std::string path_;
  bool clear_ = false, list_ = false;
};

}  // namespace

std::unique_ptr<Verb> statusVerb() {
  return std::make_unique<StatusVerb>();
}
std::unique_ptr<Verb> resetVerb() {
  return std::make_unique<ResetVerb>();
}
std::unique_ptr<Verb> payloadVerb() {
  return std::make_unique<PayloadVerb>();
}
std::unique_ptr<Verb> truthVerb() {
  return std::make_unique<TruthVerb>();
}
std::unique_ptr<Verb> scenarioVerb() {
  return std::make_unique<ScenarioVerb>();
}
std::unique_ptr<Verb> faultsVerb() {
  return std::make_unique<FaultsVerb>();
}

DaemonLink::DaemonLink(const GlobalOptions& g)
    : session_(ctx_, g.endpoint, std::chrono::milliseconds(g.timeout_ms),
               net::curveClient(g.curve_key, g.server_key)) {}

void print(const GlobalOptions& g, const nlohmann::json& j, const std::string& text) {
  std::printf("%s\n", g.json ? j.dump().c_str() : text.c_str());
}

void printError(const GlobalOptions& g, const std::string& code, const std::string& message) {
  const nlohmann::json j{{"error", {{"code", code}, {"message", message}}}};
  std::fprintf(stderr, "%s\n", g.json ? j.dump().c_str() : ("hilctl: " + message).c_str());
}

std::string keyValueLines(const nlohmann::json& j) {
  std::string out;
  char line[512];
  for (const auto& [k, v] : j.items()) {
    std::snprintf(line, sizeof line, "%-24s %s\n", k.c_str(), v.dump().c_str());
    out += line;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

}  // namespace hil::client
