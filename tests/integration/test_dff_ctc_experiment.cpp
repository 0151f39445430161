// The DFF-vs-CTC paper's path test end to end: hilctl starts a private daemon with the
// RV-2AJ and runs hil-controller with computed torque and with dynamic feedforward
// against it as separate processes over real sockets, the load on for the last case.
#include <gtest/gtest.h>

#include "experiment_run.h"
#include "slurp.h"

namespace hil::test {
namespace {

double err(const nlohmann::json& c, const char* what) {
  return c.at("path_error_um").at(what).get<double>();
}

TEST(DffCtcExperiment, CtcAsCalibratedDffAsMeasuredAndTheLoadFelt) {
  const ExperimentRun run =
      runExperiment("dff-ctc", std::string(HIL_TEST_DATA) + "/dff_ctc_short.yaml");
  const auto& cases = run.result.at("cases");
  ASSERT_EQ(cases.size(), 3u);
  const nlohmann::json &ctc = cases[0], &dff = cases[1], &loaded = cases[2];
  EXPECT_EQ(ctc.at("controller"), "ctc");
  EXPECT_EQ(dff.at("controller"), "dff");
  // The calibrated row (the paper's 78 um, read as the largest per-axis error).
  EXPECT_NEAR(err(ctc, "max_axis"), 78.0, 4.0);
  EXPECT_GE(err(ctc, "max"), err(ctc, "max_axis"));
  // As measured on 2026-12-15 (the prediction; see the issue note): DFF's RMS error below
  // CTC's, its settled error a third of CTC's, its maximum not below CTC's.
  EXPECT_LT(err(dff, "rms"), 0.85 * err(ctc, "rms"));
  EXPECT_LT(dff.at("settle_error_um").at("max").get<double>(),
            0.5 * ctc.at("settle_error_um").at("max").get<double>());
  EXPECT_GT(err(dff, "max_axis"), err(ctc, "max_axis"));
  // The unknown 2 kg is felt: a larger error for the same law.
  EXPECT_GT(err(loaded, "rms"), 1.1 * err(ctc, "rms"));
  // 2 s of line at 1 ms.
  EXPECT_EQ(ctc.at("path_error_um").at("samples"), 2000);
  EXPECT_GT(slurp(ctc.at("files").get<std::string>() + "-errors.csv").size(), 2500u * 80u);
  EXPECT_FALSE(slurp(run.dir + "/dff-ctc.png").empty());
  // A file without `plants` is one plant, the real-arm reading.
  for (const auto& c : cases) EXPECT_EQ(c.at("plant"), "real");
}

// On the paper's own plant (rigid, armature, no friction), omega calibrated there on the
// CTC row: DFF comes within the paper's 45 um +- a quarter, below CTC as in the paper
// (measured 2026-12-25: CTC 78.4, DFF 49.8 um). On the real-arm reading it is 96.
TEST(DffCtcExperiment, OnTheCadPlantDffComesNearThePaperAndBelowCtc) {
  const ExperimentRun run =
      runExperiment("dff-ctc", std::string(HIL_TEST_DATA) + "/dff_ctc_cad.yaml");
  const auto& cases = run.result.at("cases");
  ASSERT_EQ(cases.size(), 2u);
  const nlohmann::json &ctc = cases[0], &dff = cases[1];
  EXPECT_EQ(ctc.at("plant"), "cad");
  EXPECT_EQ(dff.at("plant"), "cad");
  EXPECT_NEAR(err(ctc, "max_axis"), 78.0, 4.0);  // the calibration
  EXPECT_NEAR(err(dff, "max_axis"), 45.0, 11.0) << dff.dump();
  EXPECT_LT(err(dff, "max_axis"), 0.75 * err(ctc, "max_axis"));
  EXPECT_FALSE(dff.contains("remark")) << dff.dump();
}

}  // namespace
}  // namespace hil::test
