#pragma once
// Runs `hilctl --json experiment NAME` as a process (it starts its own daemon) and
// returns the JSON it printed and its output folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hil/util/child_process.h"
#include "scratch.h"

namespace hil::test {

struct ExperimentRun {
  nlohmann::json result;
  std::string dir;
};

inline ExperimentRun runExperiment(const std::string& name, const std::string& file = {}) {
  const std::string dir = scratchPath(name);
  std::filesystem::create_directories(dir);
  std::vector<std::string> argv{
      std::string(HIL_BIN_DIR) + "/hilctl", "--json", "experiment", name, "--out", dir, "--keep"};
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

}  // namespace hil::test
