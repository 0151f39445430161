#pragma once
// A whole file as a string (logs, JSON, CSV), empty if it cannot be read.
#include <fstream>
#include <sstream>
#include <string>

namespace hil::test {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace hil::test
