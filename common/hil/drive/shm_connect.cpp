#include "hil/drive/shm_connect.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hil/drive/shm_segment.h"
#include "hil_arm/errors.h"

namespace hil::drive {

int shmConnectSocket(const ShmEndpoint& parsed, const std::string& endpoint) {
  socklen_t length = 0;
  const sockaddr_un addr = shmSocketAddress(parsed.name, length);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), length) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw hil_arm::NetworkException("no drive server at " + endpoint + " (" + std::strerror(err) +
                                    "): is hil-emulator or hil-bridge running with --drive " +
                                    endpoint + "?");
  }
  return fd;
}

bool shmSendConnectPacket(int socket, std::span<const uint8_t> first) {
  const ShmConnectHeader h{kShmMagic, kShmTransportVersion, kShmAccepted};
  return shmSendPacket(socket, {reinterpret_cast<const uint8_t*>(&h), sizeof h}, first, -1);
}

int shmAwaitServerPacket(int socket, std::span<uint8_t> rx, long& size,
                         std::chrono::milliseconds timeout, bool segment,
                         const std::string& endpoint) {
  pollfd p{socket, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
    throw hil_arm::HandshakeTimeout("no answer from the drive endpoint " + endpoint + " within " +
                                    std::to_string(timeout.count()) + " ms");
  }
  int fd = -1;
  const long n = shmReceivePacket(socket, rx, fd);
  size = n;
  ShmConnectHeader h{};
  if (n >= static_cast<long>(sizeof h)) std::memcpy(&h, rx.data(), sizeof h);
  const bool refused_hello = segment && h.refused == kShmRefusedReply && fd < 0;
  const bool expected =
      h.magic == kShmMagic && (h.refused == kShmRefusedText || refused_hello ||
                               (h.refused == kShmAccepted && (fd >= 0) == segment));
  if (expected && h.refused != kShmRefusedText) return fd;
  if (fd >= 0) ::close(fd);
  if (!expected) {
    throw hil_arm::NetworkException(
        "drive endpoint " + endpoint +
        (n <= 0 ? " closed the connection" : " answered with something else"));
  }
  throw hil_arm::NetworkException(
      "drive endpoint " + endpoint + " refused the connection: " +
      std::string(reinterpret_cast<const char*>(rx.data()) + sizeof h, n - sizeof h));
}

}  // namespace hil::drive
