// The DOB-DPF experiments end to end: hilctl starts a private daemon and runs
// hil-controller against it as separate processes over real sockets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "experiment_run.h"
#include "slurp.h"

namespace hil::test {
namespace {

double rms(const nlohmann::json& c) {
  return c.at("contour_error_mm").at("rms");
}

double trackerRms(const nlohmann::json& c) {
  return c.at("tracker_contour_error_mm").at("rms");
}

TEST(CircleExperiment, Table1ConventionalAsCalibratedAndDobDpfAsPredicted) {
  const ExperimentRun table1 = runExperiment("table1");
  const auto& cases = table1.result.at("cases");
  ASSERT_EQ(cases.size(), 8u);
  EXPECT_EQ(cases[0].at("controller"), "conventional");
  EXPECT_EQ(cases[1].at("payload_kg"), 2.2);
  EXPECT_EQ(cases[3].at("controller"), "dob-dpf");
  // Measured as the paper measures (calibrated tracker, worktable frame). The baseline
  // rows are what the unit's error sources and stiffness were calibrated on (issue 13):
  // Table 1's 0.59 mm unloaded and 2.30 mm with 2.2 kg, within the stated bounds.
  EXPECT_NEAR(trackerRms(cases[0]), 0.59, 0.1);
  EXPECT_NEAR(trackerRms(cases[1]), 2.30, 0.2);
  const double conventional = trackerRms(cases[1]) - trackerRms(cases[0]);
  const double dob_dpf = trackerRms(cases[3]) - trackerRms(cases[2]);
  EXPECT_GT(cases[0].at("contour_error_mm").at("samples").get<int>(), 10000);  // 1 kHz
  // The prediction (issue 3): DOB-DPF removes most of the sag.
  EXPECT_LT(dob_dpf, conventional / 3.0);
  EXPECT_LT(trackerRms(cases[3]), 1.0);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_GT(cases[i].at("tracker_contour_error_mm").at("samples").get<int>(), 2500);  // 250 Hz
  }
  // Ground truth sees the arm's absolute error as well (its as-built geometry, a few mm),
  // which a calibration fitted to commanded positions cannot: the calibrated tracker is as
  // far from the truth at rest as the arm is from its commands, not further.
  const double arm = table1.result.at("calibration_arm_error_mm").get<double>();
  EXPECT_GT(arm, 0.5);
  EXPECT_LT(table1.result.at("calibration_rest_error_mm").get<double>(), arm + 0.1);
  EXPECT_GT(rms(cases[0]), trackerRms(cases[0]));
  // A figure beyond the paper's stated tolerance carries its reason (the DOB-DPF peak);
  // the calibrated rows, within theirs, carry none.
  EXPECT_FALSE(cases[0].contains("remark")) << cases[0].dump();
  EXPECT_FALSE(cases[1].contains("remark")) << cases[1].dump();
  ASSERT_TRUE(cases[3].contains("remark")) << cases[3].dump();
  EXPECT_NE(cases[3].at("remark").get<std::string>().find("peak"), std::string::npos);
  // The DPF fed by the tracker removes the sag as well.
  EXPECT_EQ(cases[4].at("controller"), "tracker-dpf");
  EXPECT_LT(trackerRms(cases[5]) - trackerRms(cases[4]), conventional / 3.0);

  // Lockstep across processes: the circle experiment runs the same program on the same
  // emulator configuration in another daemon; its cases are bit-identical (the
  // controller logs every encoder reading it got).
  const ExperimentRun circle = runExperiment("circle");
  ASSERT_EQ(circle.result.at("cases").size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(circle.result.at("cases")[i].at("contour_error_mm"), cases[i].at("contour_error_mm"));
  }
  const std::string log = slurp(table1.dir + "/case2-conventional.csv");
  EXPECT_GT(log.size(), 1000u);
  EXPECT_EQ(log, slurp(circle.dir + "/case2-conventional.csv"));
  // Fig. 9's plot, and the data it was drawn from.
  EXPECT_GT(slurp(table1.dir + "/table1.png").size(), 10000u);
  EXPECT_GT(slurp(table1.dir + "/case4-dob-dpf-tracker-contour.csv").size(), 2500u * 20u);
}

double point(const nlohmann::json& p, const char* key) {
  return p.at(key).get<double>();
}

// The paper's Fig. 6 trend with the DPF fed by the tracker, at the sweep's two ends.
TEST(TauSweep, ErrorGrowsWithTauAndAccelerationFalls) {
  const ExperimentRun run =
      runExperiment("tau-sweep", std::string(HIL_TEST_DATA) + "/tau_sweep_short.yaml");
  const auto& series = run.result.at("series");
  ASSERT_EQ(series.size(), 1u);
  const auto& pts = series[0].at("points");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].at("tau_s"), 0.005);
  EXPECT_EQ(pts[1].at("tau_s"), 0.5);
  // 20 N through joints of a few thousand N m/rad: about a millimetre, not zero.
  EXPECT_GT(point(pts[0], "peak_error_mm"), 0.3);
  EXPECT_LT(point(pts[1], "peak_error_mm"), 5.0);
  EXPECT_GT(point(pts[1], "peak_error_mm"), 1.2 * point(pts[0], "peak_error_mm"));
  EXPECT_GT(point(pts[0], "peak_accel_band_m_s2"), 1.1 * point(pts[1], "peak_accel_band_m_s2"));
  EXPECT_GT(slurp(run.dir + "/sinusoid-tauref-truth.csv").size(), 3000u * 20u);
}

// The DPF's two limits (section 2 of the paper), on the emulated arm with the tracker
// under a constant 20 N: a very large tau leaves the deflection as the semi-closed loop
// does; a very small one removes it as the fully closed loop does.
TEST(DualPositionFeedback, LargeTauIsSemiClosedAndSmallTauFullyClosedOnTheArm) {
  const ExperimentRun large =
      runExperiment("tau-sweep", std::string(HIL_TEST_DATA) + "/dpf_large_tau.yaml");
  const auto& l = large.result.at("series")[0];
  const double semi = point(l.at("reference"), "end_error_mm");
  EXPECT_GT(semi, 0.5);  // 20 N sags the semi-closed loop by about a millimetre
  EXPECT_NEAR(point(l.at("points")[0], "end_error_mm"), semi, 0.05 * semi);

  const ExperimentRun small =
      runExperiment("tau-sweep", std::string(HIL_TEST_DATA) + "/dpf_small_tau.yaml");
  const auto& s = small.result.at("series")[0];
  const double fully = point(s.at("reference"), "end_error_mm");
  EXPECT_LT(fully, 0.1 * semi);
  EXPECT_NEAR(point(s.at("points")[0], "end_error_mm"), fully, 0.05);
}

// Section 3.3's measurement recovers the emulator's (as-built) joint stiffness within 5 %,
// through the probe and the stall torques alone; its file is what the controllers read.
TEST(Stiffness, IdentificationRecoversTheAsBuiltStiffnessWithin5Percent) {
  const ExperimentRun run =
      runExperiment("stiffness", std::string(HIL_TEST_DATA) + "/stiffness_short.yaml");
  const auto& joints = run.result.at("joints");
  ASSERT_EQ(joints.size(), 5u);
  for (const auto& j : joints) {
    EXPECT_EQ(j.at("repeats_nm_per_rad").size(), 2u);
    EXPECT_LT(std::abs(j.at("error_rel").get<double>()), 0.05) << j.dump();
    EXPECT_GT(j.at("lever_m").get<double>(), 0.05);
  }
  const std::string written = slurp(run.result.at("written").get<std::string>());
  EXPECT_NE(written.find("stiffness_nm_per_rad: ["), std::string::npos) << written;
  EXPECT_GT(slurp(run.dir + "/stiffness.png").size(), 10000u);  // the plot
}

}  // namespace
}  // namespace hil::test
