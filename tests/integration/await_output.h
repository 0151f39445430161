#pragma once
// Waiting on what a process under test does, and reading what it printed: pollUntil
// polls a condition, lastJson takes the last JSON line of an output (hilctl --json).
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace hil::test {

//! Polls `done` every 20 ms, at most `tries` times; true once it holds.
template <typename F>
bool pollUntil(F done, int tries = 6000) {
  for (int i = 0; i < tries; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

//! The last line of `path` that opens a JSON object, parsed; {} when there is none.
inline nlohmann::json lastJson(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '{') last = line;
  }
  return last.empty() ? nlohmann::json::object() : nlohmann::json::parse(last);
}

}  // namespace hil::test
