// The ABDOB paper's Table 1 end to end: hilctl starts a private daemon, switches it
// between the vertical and the horizontal arm, and runs hil-controller with the Cartesian
// PD and the ABDOB against it as separate processes over real sockets.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiment_run.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

double axis(const nlohmann::json& c, const char* what, const char* a) {
  return c.at(what).at(a).get<double>();
}

TEST(AbdobExperiment, PdAsCalibratedInBothPlanesAndTheObserverBetterThanPd) {
  const ExperimentRun run = runExperiment("abdob");
  const auto& cases = run.result.at("cases");
  ASSERT_EQ(cases.size(), 4u);
  std::map<std::string, nlohmann::json> by;  // "pd vertical", ...
  for (const auto& c : cases)
    by[c.at("controller").get<std::string>() + " " + c.at("plane").get<std::string>()] = c;
  for (const std::string plane : {"vertical", "horizontal"}) {
    const nlohmann::json& pd = by.at("pd " + plane);
    const nlohmann::json& ab = by.at("abdob " + plane);
    // The PD rows are the calibration (Table 1 read in cm): within 3 %.
    EXPECT_NEAR(axis(pd, "rms_error_mm", "x"), 1.537, 0.05) << plane;
    EXPECT_NEAR(axis(pd, "rms_error_mm", "y"), 2.912, 0.09) << plane;
    // The prediction's ranking: the observer improves both axes with the same gains.
    for (const char* a : {"x", "y"}) {
      EXPECT_LT(axis(ab, "rms_error_mm", a), 0.9 * axis(pd, "rms_error_mm", a)) << plane << a;
      EXPECT_LT(axis(ab, "peak_error_mm", a), axis(pd, "peak_error_mm", a)) << plane << a;
      // Rigid joints: the encoders' FK and ground truth differ by quantization and the
      // encoders' as-built offsets only.
      for (const nlohmann::json* c : {&pd, &ab}) {
        EXPECT_NEAR(axis(*c, "rms_error_mm", a), axis(c->at("ground_truth"), "rms_error_mm", a),
                    0.1)
            << plane << a;
      }
    }
    // The calibrated PD is within the paper's tolerance; the prediction beyond it says why.
    EXPECT_FALSE(pd.contains("remark")) << pd.dump();
    ASSERT_TRUE(ab.contains("remark")) << ab.dump();
    EXPECT_NE(ab.at("remark").get<std::string>().find("ideal rigid arm"), std::string::npos);
    // 24 s of path at 10 ms.
    EXPECT_NEAR(ab.at("samples").get<double>(), 2400, 2) << plane;
    EXPECT_GT(slurp(ab.at("files").get<std::string>() + "-errors.csv").size(), 2400u * 60u);
  }
  EXPECT_TRUE(std::filesystem::exists(run.dir + "/abdob.png"));
  // With --json too, the progress of every case is on stderr, to its end.
  const std::string out = slurp(run.dir + "/hilctl.out");
  EXPECT_NE(out.find("hilctl: case 1 of 4, pd (vertical): "), std::string::npos) << out;
  EXPECT_NE(out.find("hilctl: case 4 of 4, abdob (horizontal): 100 % of the path, 0.0 s left"),
            std::string::npos)
      << out;
}

// The abdob experiment on the vertical arm over a 2 s path, its accelerometer's samples
// `latency` late; the one case's JSON.
nlohmann::json abdobWithAccelerometerLatency(const std::string& name, const std::string& latency) {
  const std::string src = HIL_SOURCE_DIR, dir = scratchPath(name);
  std::filesystem::create_directories(dir);
  std::string emu = slurp(src + "/configs/emulator/planar_2link.yaml");
  const std::string seed = "    seed: 7\n";
  emu.replace(emu.find(seed), seed.size(), seed + "    latency_s: " + latency + "\n");
  emu.replace(emu.find("../robots/"), 10, src + "/configs/robots/");
  std::ofstream(dir + "/emulator.yaml") << emu;
  const std::string ctl = src + "/configs/controller/planar_2link_";
  std::ofstream(dir + "/experiment.yaml")
      << "planes: {vertical: " << dir << "/emulator.yaml}\n"
      << "controllers:\n  pd: {vertical: " << ctl << "cartesian_pd.yaml}\n"
      << "  abdob: {vertical: " << ctl << "abdob.yaml}\n"
      << "cases: [{controller: abdob, plane: vertical}]\nevaluate: path\n"
      << "program:\n  tool_direction: [1, 0, 0]\n  segments:\n"
      << "    - {type: dwell, duration_s: 0.5}\n"
      << "    - {type: cosine, stroke_mm: [0, 0, -20], period_s: 2, cycles: 1, tag: path}\n";
  const ExperimentRun run = runExperiment("abdob", dir + "/experiment.yaml");
  EXPECT_EQ(run.result.at("cases").size(), 1u) << run.result.dump();
  return run.result.at("cases").at(0);
}

// An accelerometer whose samples arrive 2.5 periods late: the observer is not ready for
// the first periods, and the controller steps the drives disabled until it is. Those
// frames once went out without the drives' interface (these take a digital torque), and
// every such run stopped after its first command (issue 32).
TEST(AbdobExperiment, RunsWithALateAccelerometerAsWithAPromptOne) {
  const nlohmann::json prompt = abdobWithAccelerometerLatency("prompt-accelerometer", "0");
  const nlohmann::json late = abdobWithAccelerometerLatency("late-accelerometer", "0.025");
  EXPECT_EQ(late.at("samples"), prompt.at("samples")) << late.dump();
  for (const nlohmann::json* c : {&prompt, &late}) {
    EXPECT_LT(axis(*c, "rms_error_mm", "y"), 1.0) << c->dump();  // a slow 20 mm path
  }
  // The observer acts on what it measured: a late measurement is a different run.
  EXPECT_NE(axis(late, "rms_error_mm", "y"), axis(prompt, "rms_error_mm", "y"));
}
}  // namespace
}  // namespace hil::test
