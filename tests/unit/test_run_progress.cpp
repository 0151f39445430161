// An experiment's progress on stderr: case n of N, the controller, the percentage of the
// path and the time left at the rate so far; a line per quarter into a pipe.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "hilctl/run_progress.h"
#include "scratch.h"

namespace hil::client {
namespace {

using Clock = RunProgress::Clock;

std::string contents(std::FILE* f) {
  std::string text(static_cast<size_t>(std::ftell(f)), '\0');
  std::rewind(f);
  text.resize(std::fread(text.data(), 1, text.size(), f));
  return text;
}

TEST(RunProgress, TheTextNamesTheCaseThePercentageAndTheTimeLeft) {
  EXPECT_EQ(progressText({2, 6, "dob-dpf"}, 0.5, 3.25),
            "hilctl: case 2 of 6, dob-dpf:  50 % of the path, 3.2 s left");
  EXPECT_EQ(progressText({0, 0, "hold-tau0.1"}, 1.5, std::nullopt),
            "hilctl: hold-tau0.1: 100 % of the path");
}

TEST(RunProgress, IntoAPipeEachQuarterIsOneLineWithTheTimeLeftAtTheRateSoFar) {
  std::FILE* f = std::tmpfile();
  RunProgress p({1, 2, "conventional"}, f, false);
  const Clock::time_point t0{};
  p.update(0, 1000, t0);
  p.update(10, 1000, t0 + std::chrono::seconds(1));
  p.update(260, 1000, t0 + std::chrono::seconds(2));  // 250 cycles a second
  p.update(270, 1000, t0 + std::chrono::seconds(2));  // same quarter: no line
  p.update(1000, 1000, t0 + std::chrono::seconds(5));
  p.finish();
  const std::string text = contents(f);
  std::fclose(f);
  EXPECT_EQ(text,
            "hilctl: case 1 of 2, conventional:   0 % of the path\n"
            "hilctl: case 1 of 2, conventional:  26 % of the path, 3.0 s left\n"
            "hilctl: case 1 of 2, conventional: 100 % of the path, 0.0 s left\n");
}

TEST(RunProgress, TheProgramsCyclesAreReadFromTheControllersLog) {
  const std::string path = hil::test::scratchPath("run-progress-controller.log");
  std::ofstream(path) << "hil-controller: something first\n"
                         "hil-controller: program of 4500 cycles (4.500 s)\n";
  EXPECT_EQ(programCycles(path), 4500u);
  std::ofstream(path) << "hil-controller: not yet\n";
  EXPECT_EQ(programCycles(path), std::nullopt);
}

}  // namespace
}  // namespace hil::client
