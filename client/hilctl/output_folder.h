#pragma once
// What an experiment leaves on disk: the size of its output folder and, unless --keep,
// removing the bulky per-run files (controller logs, ground truth, daemon logs,
// recordings) while keeping what the run is for (result.json, its plot, the controllers'
// summaries and the configs it ran).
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
// Whether `name` is one of the bulky files: a log or a recording (.csv, .log, .hilrec).
bool isBulky(const std::string& name);
// Removes the bulky files under `folder` (not in its subfolders).
CleanResult cleanFolder(const std::string& folder);

}  // namespace hil::client
