#include "proc_sample.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace hil::bench {

ProcSample sampleProcess(pid_t pid) {
  ProcSample s;
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream in(dir + "/status");
  std::string line;
  const auto value = [&](const char* key) {
    return std::stol(line.substr(std::string(key).size()));
  };
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) s.rss_kb = value("VmRSS:");
    if (line.rfind("VmHWM:", 0) == 0) s.hwm_kb = value("VmHWM:");
    if (line.rfind("Threads:", 0) == 0) s.threads = static_cast<int>(value("Threads:"));
  }
  std::error_code ec;
  int fds = 0;
  for (auto it = std::filesystem::directory_iterator(dir + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++fds;
  }
  if (!ec && s.rss_kb >= 0) s.fds = fds;
  return s;
}

}  // namespace hil::bench
