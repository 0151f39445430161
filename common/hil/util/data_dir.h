#pragma once
// Where hil-arm's shared files are at run time: the default configs (configs/) and the
// Python client and plot script (python/). Resolved from the running program, not baked
// in at build time, so that an installed, copied or moved tree uses its own files:
// $HIL_ARM_DATA_DIR when set, else <the program's folder>/../share/hil-arm (an install
// prefix, or the build tree, where CMake links share/hil-arm to the source tree).
#include <string>

namespace hil {

// The data folder; throws std::runtime_error naming where it looked when it has no
// configs/ folder.
std::string dataDir();

// dataDir() + "/" + relative, e.g. dataPath("configs/emulator/dobdpf.yaml").
std::string dataPath(const std::string& relative);

// For --help texts: the data folder, or "none found" (a run then needs explicit paths).
std::string dataDirForHelp();
// "WHAT (default: RELATIVE in the data folder, DIR)" for an option's --help.
std::string withDefaultHelp(const std::string& what, const std::string& relative);

}  // namespace hil
