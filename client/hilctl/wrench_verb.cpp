// `hilctl wrench`: an external force at the flange, as a shape or from a CSV table.
#include <array>
#include <cstdlib>
#include <fstream>

#include "hilctl/session_verbs.h"

namespace hil::client {
namespace {

// t_s,fx_n,fy_n,fz_n per line; a header line and # comments allowed.
void readTable(const std::string& file, v3::WrenchProfile& p) {
  std::ifstream in(file);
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
      throw std::runtime_error(file + ":" + std::to_string(n) + ": expected t_s,fx_n,fy_n,fz_n");
    }
    auto* s = p.add_table();
    s->set_t_s(v[0]);
    s->mutable_force_n()->set_x(v[1]);
    s->mutable_force_n()->set_y(v[2]);
    s->mutable_force_n()->set_z(v[3]);
  }
}

class WrenchVerb : public Verb {
 public:
  const char* name() const override { return "wrench"; }
  const char* help() const override {
    return "apply an external force at the flange (a reset removes it)";
  }
  void options(CLI::App& s) override {
    s.add_option("--shape", shape_, "none | constant | sinusoid | square (--csv: table)")
        ->check(CLI::IsMember({"none", "constant", "sinusoid", "square"}))
        ->capture_default_str();
    s.add_option("--csv", csv_,
                 "force against time from a CSV file: t_s,fx_n,fy_n,fz_n per line (a header "
                 "line allowed); linear between samples, the last one held")
        ->check(CLI::ExistingFile);
    s.add_option("--force", force_, "amplitude in N, robot base frame: fx,fy,fz")
        ->delimiter(',')
        ->expected(3);
    s.add_option("--frequency", frequency_, "Hz, for sinusoid and square");
    s.add_option("--duration", duration_, "s, 0 = until replaced");
  }
  int run(const GlobalOptions& g) override {
    v3::WrenchProfile p;
    p.set_shape(shape_ == "none"       ? v3::WrenchProfile::SHAPE_NONE
                : shape_ == "constant" ? v3::WrenchProfile::SHAPE_CONSTANT
                : shape_ == "sinusoid" ? v3::WrenchProfile::SHAPE_SINUSOID
                                       : v3::WrenchProfile::SHAPE_SQUARE);
    p.mutable_force_n()->set_x(force_[0]);
    p.mutable_force_n()->set_y(force_[1]);
    p.mutable_force_n()->set_z(force_[2]);
    p.set_frequency_hz(frequency_);
    p.set_duration_s(duration_);
    if (!csv_.empty()) {
      p.set_shape(v3::WrenchProfile::SHAPE_TABLE);
      shape_ = "table";
      readTable(csv_, p);
    }
    const int64_t start = DaemonLink(g)->setWrench(p);
    const nlohmann::json j{{"shape", shape_},
                           {"force_n", force_},
                           {"frequency_hz", frequency_},
                           {"start_time_ns", start},
                           {"duration_s", duration_}};
    print(g, j, "wrench " + j.dump());
    return 0;
  }

 private:
  std::string shape_ = "constant", csv_;
  std::vector<double> force_{0.0, 0.0, 0.0};
  double frequency_ = 0.0, duration_ = 0.0;
};

}  // namespace

std::unique_ptr<Verb> wrenchVerb() {
  return std::make_unique<WrenchVerb>();
}

}  // namespace hil::client
