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

ExperimentRun runExperiment(const std::string& tag) {
  const std::string dir = "/tmp/hil-test-" + std::to_string(getpid()) + "-" + tag;
  std::filesystem::create_directories(dir);
  auto p = ChildProcess::start(
      {std::string(HIL_BIN_DIR) + "/hilctl", "--json", "experiment", "circle", "--out", dir},
      dir + "/hilctl.out");
  const int code = p.wait(std::chrono::minutes(5)).value_or(-1);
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

TEST(CircleExperiment, ConventionalControllerSagsUnderThePayloadAsCalibrated) {
  const ExperimentRun run = runExperiment("a");
  const auto& cases = run.result.at("cases");
  ASSERT_EQ(cases.size(), 2u);
  const double rms0 = cases[0].at("contour_error_mm").at("rms");
  const double rms1 = cases[1].at("contour_error_mm").at("rms");
  EXPECT_EQ(cases[0].at("payload_kg"), 0.0);
  EXPECT_EQ(cases[1].at("payload_kg"), 2.2);
  // Stated bounds: unloaded within the paper's 0.59 mm class (below 1 mm); the 2.2 kg
  // sag the paper's +1.71 mm within 25 %.
  EXPECT_LT(rms0, 1.0);
  EXPECT_GT(rms1 - rms0, 1.71 * 0.75);
  EXPECT_LT(rms1 - rms0, 1.71 * 1.25);
  EXPECT_GT(cases[0].at("samples").get<int>(), 10000);  // the whole circle at 1 kHz

  // Lockstep across processes: a second run gives bit-identical feedback (the
  // controller logs every encoder reading) and the same contour errors.
  const ExperimentRun again = runExperiment("b");
  EXPECT_EQ(again.result.at("cases"), run.result.at("cases"));
  const std::string log_a = slurp(run.dir + "/case2-conventional.csv");
  EXPECT_GT(log_a.size(), 1000u);
  EXPECT_EQ(log_a, slurp(again.dir + "/case2-conventional.csv"));
}

}  // namespace
}  // namespace hil::test
