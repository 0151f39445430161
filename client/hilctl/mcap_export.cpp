#include "hilctl/mcap_export.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "hil/util/child_process.h"

namespace hil::client {

nlohmann::json exportMcap(const std::string& recording, const std::string& mcap,
                          const std::string& bin_dir) {
  const auto exporter = std::filesystem::path(bin_dir) / "hil-mcap-export";
  if (!std::filesystem::exists(exporter)) {
    throw std::runtime_error(
        exporter.string() +
        " is missing beside hilctl: in a build tree `bash scripts/setup.sh` makes it (with "
        "node and client/web's packages); an install has it when the build it came from did");
  }
  const auto log = std::filesystem::temp_directory_path() /
                   ("hilctl-mcap-" + std::to_string(::getpid()) + ".log");
  auto child = ChildProcess::start({exporter.string(), recording, mcap}, log.string());
  const auto code = child.wait(std::chrono::hours(1));
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  in.close();
  std::filesystem::remove(log);
  if (!code || *code != 0) {
    throw std::runtime_error("MCAP export failed: " + (last.empty() ? "no output" : last));
  }
  auto j = nlohmann::json::parse(last, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error("MCAP export: unexpected output: " + last);
  return j;
}

}  // namespace hil::client
