#pragma once
// The co-located drive endpoint, shm://NAME[?spin_us=N][&allow_uid=U,V]: an abstract Unix
// SOCK_SEQPACKET socket named "hil-drive/NAME" for connecting, and a shared-memory segment
// per connection for the messages (ShmRing). The abstract namespace leaves no file behind
// after a crash, and a second bind of the same name fails: an endpoint in use is refused,
// never taken over. Peers are admitted by their user id (SO_PEERCRED): this machine's own
// user, or one of allow_uid. CURVE does not apply (the bytes never leave the machine).
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/un.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hil::drive {

struct ShmEndpoint {
  std::string name;
  //! Spin this long before sleeping on the futex (0: sleep at once). A spin keeps a core
  //! busy per side while it waits: worth it only in lockstep on a machine with a core
  //! to spare per side (benchmarks, campaigns), never in realtime on a shared host.
  int64_t spin_ns = 0;
  std::vector<uid_t> allow_uids;  //!< users admitted besides this process's own
};

bool isShmEndpoint(const std::string& endpoint);
//! Parses shm://NAME[?spin_us=N][&allow_uid=U,V]; throws std::runtime_error naming the
//! endpoint and the bad part.
ShmEndpoint parseShmEndpoint(const std::string& endpoint);
//! The abstract socket address of `name` (sun_path[0] == 0); `length` for bind/connect.
sockaddr_un shmSocketAddress(const std::string& name, socklen_t& length);
//! Empty when a peer of user `peer_uid` may connect; otherwise why not.
std::string shmPeerRefusal(uid_t peer_uid, uid_t own_uid, const std::vector<uid_t>& allow_uids);

}  // namespace hil::drive
