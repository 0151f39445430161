#pragma once
// What an experiment leaves on disk: the size of its output folder and, with --clean,
// removing the bulky per-run files (controller logs, ground truth, daemon logs) while
// keeping what the run is for (result.json and its plot).
#include <cstdint>
#include <string>
#include <vector>

namespace hil::client {

// Bytes of the regular files under `folder` (0 if it does not exist).
uint64_t folderBytes(const std::string& folder);

// "182.4 MB", "12 kB", "512 B".
std::string formatBytes(uint64_t bytes);

struct CleanResult {
  uint64_t removed_files = 0, removed_bytes = 0;
};
// Removes everything under `folder` except the files named in `keep` (file names).
CleanResult cleanFolder(const std::string& folder, const std::vector<std::string>& keep);

}  // namespace hil::client
