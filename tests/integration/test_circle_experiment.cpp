// The vertical slice end to end: hilctl starts a private daemon and runs hil-controller
// against it as separate processes over real sockets, for the DOB-DPF paper's circle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hil/util/child_process.h"

namespace hil::test {
namespace {

struct ExperimentRun {
  nlohmann::json result;
  std::string dir;
};

ExperimentRun runExperiment(const std::string& name, const std::string& file = {}) {
  const std::string dir = "/tmp/hil-test-" + std::to_string(getpid()) + "-" + name;
  std::filesystem::create_directories(dir);
  std::vector<std::string> argv{
      std::string(HIL_BIN_DIR) + "/hilctl", "--json", "experiment", name, "--out", dir};
  if (!file.empty()) {
    argv.push_back("--file");
    argv.push_back(file);
  }
  auto p = ChildProcess::start(argv, dir + "/hilctl.out");
  const int code = p.wait(std::chrono::minutes(10)).value_or(-1);
  std::ifstream in(dir + "/hilctl.out");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(code, 0) << text;
  const auto brace = text.find('{');
  if (brace == std::string::npos) {
    ADD_FAILURE() << "no JSON in: " << text;
    return {nlohmann::json::object(), dir};
  }
  return {nlohmann::json::parse(text.substr(brace)), dir};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

double rms(const nlohmann::json& c) {
  return c.at("contour_error_mm").at("rms");
}

TEST(CircleExperiment, Table1ConventionalAsCalibratedAndDobDpfAsPredicted) {
  const ExperimentRun table1 = runExperiment("table1");
  const auto& cases = table1.result.at("cases");
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].at("controller"), "conventional");
  EXPECT_EQ(cases[1].at("payload_kg"), 2.2);
  EXPECT_EQ(cases[3].at("controller"), "dob-dpf");
  const double conventional = rms(cases[1]) - rms(cases[0]);
  const double dob_dpf = rms(cases[3]) - rms(cases[2]);
  // Stated bounds: unloaded below 1 mm RMS (the paper's class, 0.59 mm); the calibrated
  // 2.2 kg sag of the conventional controller the paper's +1.71 mm within 25 %.
  EXPECT_LT(rms(cases[0]), 1.0);
  EXPECT_GT(conventional, 1.71 * 0.75);
  EXPECT_LT(conventional, 1.71 * 1.25);
  EXPECT_GT(cases[0].at("samples").get<int>(), 10000);  // the whole circle at 1 kHz
  // The prediction (issue 3): DOB-DPF removes most of the sag.
  EXPECT_LT(dob_dpf, conventional / 3.0);
  EXPECT_LT(rms(cases[3]), 1.0);

  // Lockstep across processes: the circle experiment runs the same program on the same
  // emulator configuration in another daemon; its cases are bit-identical (the
  // controller logs every encoder reading it got).
  const ExperimentRun circle = runExperiment("circle");
  ASSERT_EQ(circle.result.at("cases").size(), 2u);
  EXPECT_EQ(circle.result.at("cases")[0], cases[0]);
  EXPECT_EQ(circle.result.at("cases")[1], cases[1]);
  const std::string log = slurp(table1.dir + "/case2-conventional.csv");
  EXPECT_GT(log.size(), 1000u);
  EXPECT_EQ(log, slurp(circle.dir + "/case2-conventional.csv"));
}

// The sweep runs end to end and measures what a 20 N force does to the held arm. (The
// paper's trend is not asserted: with the DPF fed by the DOB, friction reversals shape
// the result; see the issue note.)
TEST(TauSweep, MeasuresTheHeldArmUnderA20NForceForEachTimeConstant) {
  const ExperimentRun run =
      runExperiment("tau-sweep", std::string(HIL_TEST_DATA) + "/tau_sweep_short.yaml");
  const auto& series = run.result.at("series");
  ASSERT_EQ(series.size(), 1u);
  const auto& pts = series[0].at("points");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].at("tau_s"), 0.005);
  EXPECT_EQ(pts[1].at("tau_s"), 0.5);
  for (const auto& p : pts) EXPECT_GT(p.at("peak_error_mm").get<double>(), 0.1);
  // 20 N through joints of a few thousand N m/rad: about a millimetre, not zero.
  EXPECT_GT(series[0].at("reference").at("peak_error_mm").get<double>(), 0.3);
  EXPECT_LT(series[0].at("reference").at("peak_error_mm").get<double>(), 5.0);
  EXPECT_GT(slurp(run.dir + "/sinusoid-tauref-truth.csv").size(), 3000u * 20u);
}

}  // namespace
}  // namespace hil::test
