#include "hil/net/ipc_socket_files.h"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "hil/net/socket_factory.h"

namespace hil::net {
namespace {

// The file behind an ipc:// endpoint, empty for anything else.
std::string socketFile(const std::string& endpoint) {
  const std::string path = ipcPath(endpoint);
  return path.empty() || path[0] == '@' ? std::string() : path;
}

std::string processName(pid_t pid) {
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name.empty() ? "unknown" : name;
}

}  // namespace

pid_t unixSocketListener(const std::string& path) {
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path) return -1;
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  pid_t pid = -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
    ucred cred{};
    socklen_t len = sizeof cred;
    pid = ::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0 ? cred.pid : 0;
  }
  ::close(fd);
  return pid;
}

void IpcSocketFiles::claim(const std::vector<std::string>& endpoints) {
  std::set<std::string> seen;
  for (const std::string& endpoint : endpoints) {
    const std::string path = socketFile(endpoint);
    if (path.empty()) continue;
    if (!seen.insert(path).second) {
      throw std::runtime_error("endpoint " + endpoint + " is given twice (drive, session and " +
                               "telemetry need a path each)");
    }
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) continue;  // free
    if (!S_ISSOCK(st.st_mode)) {
      throw std::runtime_error("endpoint " + endpoint + ": " + path +
                               " exists and is not a socket; choose another path");
    }
    if (const pid_t holder = unixSocketListener(path); holder >= 0) {
      throw std::runtime_error("endpoint " + endpoint + " is in use by pid " +
                               std::to_string(holder) + " (" + processName(holder) +
                               "): stop it, or give this daemon its own --drive, --session "
                               "and --telemetry");
    }
    ::unlink(path.c_str());  // stale: left by a daemon that was killed
  }
}

void IpcSocketFiles::bound(const std::string& endpoint) {
  const std::string path = socketFile(endpoint);
  struct stat st {};
  if (path.empty() || ::lstat(path.c_str(), &st) != 0) return;
  files_.push_back({path, st.st_dev, st.st_ino});
}

void IpcSocketFiles::removeOwn() {
  for (const File& f : files_) {
    struct stat st {};
    if (::lstat(f.path.c_str(), &st) == 0 && st.st_dev == f.device && st.st_ino == f.inode) {
      ::unlink(f.path.c_str());
    }
  }
  files_.clear();
}

}  // namespace hil::net
