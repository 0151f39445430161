#include "hil/util/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "hil/util/child_process.h"

namespace hil {

std::string dataDir() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("HIL_ARM_DATA_DIR");
  const bool from_env = env != nullptr && *env != '\0';
  const fs::path dir =
      from_env ? fs::path(env) : fs::path(executableDir()).parent_path() / "share" / "hil-arm";
  std::error_code ec;
  if (!fs::is_directory(dir / "configs", ec)) {
    throw std::runtime_error(
        "no hil-arm data folder at " + dir.string() + (from_env ? " ($HIL_ARM_DATA_DIR)" : "") +
        " (it needs configs/): run the programs from a build tree or an install prefix "
        "(cmake --install), or set HIL_ARM_DATA_DIR to a folder holding configs/ and python/");
  }
  return fs::weakly_canonical(dir, ec).string();
}

std::string dataPath(const std::string& relative) {
  return dataDir() + "/" + relative;
}

std::string dataDirForHelp() {
  try {
    return dataDir();
  } catch (const std::exception&) {
    return "none found";
  }
}

std::string withDefaultHelp(const std::string& what, const std::string& relative) {
  return what + " (default: " + relative + " in the data folder, " + dataDirForHelp() + ")";
}

}  // namespace hil
