#include "scratch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace hil::test {
namespace {

namespace fs = std::filesystem;

std::string prefix() {
  return "hil-test-" + std::to_string(::getpid()) + "-";
}

// Each ctest test is its own process, so one process's files are one test's: a suite
// of hundreds of installs and experiment logs otherwise fills the disk within days.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed() || std::getenv("HIL_KEEP_TEST_FILES")) {
      return;
    }
    std::error_code ec;
    const std::string mine = prefix();
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path(ec), ec)) {
      if (e.path().filename().string().rfind(mine, 0) == 0) fs::remove_all(e.path(), ec);
    }
  }
};

[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

std::string scratchPath(const std::string& what) {
  return (fs::temp_directory_path() / (prefix() + what)).string();
}

}  // namespace hil::test
