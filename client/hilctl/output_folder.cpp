#include "hilctl/output_folder.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace hil::client {

namespace fs = std::filesystem;

uint64_t folderBytes(const std::string& folder) {
  uint64_t bytes = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  }
  return bytes;
}

std::string formatBytes(uint64_t bytes) {
  char text[32];
  const double b = static_cast<double>(bytes);
  if (bytes >= 1'000'000) {
    std::snprintf(text, sizeof text, "%.1f MB", b * 1e-6);
  } else if (bytes >= 1'000) {
    std::snprintf(text, sizeof text, "%.0f kB", b * 1e-3);
  } else {
    std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
  }
  return text;
}

bool isBulky(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  return ext == ".csv" || ext == ".log" || ext == ".hilrec";
}

CleanResult cleanFolder(const std::string& folder) {
  CleanResult r;
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) entries.push_back(e);
  for (const fs::directory_entry& e : entries) {
    if (!e.is_regular_file(ec) || !isBulky(e.path().filename().string())) continue;
    const uint64_t bytes = e.file_size(ec);
    if (!fs::remove(e.path(), ec) || ec) throw fs::filesystem_error("cannot remove", e.path(), ec);
    r.removed_files += 1;
    r.removed_bytes += bytes;
  }
  return r;
}

}  // namespace hil::client
