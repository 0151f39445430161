#pragma once
// The socket files behind a daemon's ipc:// endpoints. libzmq's bind unlinks whatever
// file is at the path before it binds, so a second daemon on the same path would take
// the endpoint over silently; and removing "our" files at exit could delete another
// daemon's. Before binding any endpoint the daemon claims them all: a file that accepts
// a connection is in use (refused, with the pid that listens on it), one that refuses is
// stale (removed). After binding it notes each file's identity; at exit it removes only
// the files that are still the ones it created.
#include <sys/types.h>
#include <string>
#include <vector>

namespace hil::net {

class IpcSocketFiles {
 public:
  // Throws std::runtime_error naming the endpoint and its holder if any of `endpoints`
  // is in use or is not a socket, or if two of them name the same path; removes stale
  // files. Endpoints other than ipc:// files (tcp, abstract @names, empty) are skipped.
  static void claim(const std::vector<std::string>& endpoints);
  // After a bind: remembers the file `endpoint` now has (nothing for non-files).
  void bound(const std::string& endpoint);
  // Removes every remembered file that is still the one bound; forgets them all.
  void removeOwn();

 private:
  struct File {
    std::string path;
    dev_t device;
    ino_t inode;
  };
  std::vector<File> files_;
};

// The pid listening on the unix socket at `path`, -1 if nothing accepts a connection
// there (no file, or a stale one).
pid_t unixSocketListener(const std::string& path);

}  // namespace hil::net
