#include "hil/drive/shm_drive_transport.h"

#include <poll.h>
#include <sys/epoll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "hil/drive/loop_clock.h"
#include "hil/wire/drive_codec.h"

namespace hil::drive {
namespace {

constexpr int64_t kSocketCheckNs = 1'000'000;  // how soon a peer's death is seen

// Who holds an abstract name already: its pid and program, for the refusal.
std::string holderOf(const sockaddr_un& addr, socklen_t length) {
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  std::string who = "another process";
  if (fd >= 0 && ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), length) == 0) {
    ucred cred{};
    socklen_t len = sizeof cred;
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
      std::ifstream comm("/proc/" + std::to_string(cred.pid) + "/comm");
      std::string name;
      std::getline(comm, name);
      who = "pid " + std::to_string(cred.pid) + " (" + (name.empty() ? "unknown" : name) + ")";
    }
  }
  if (fd >= 0) ::close(fd);
  return who;
}

}  // namespace

ShmDriveTransport::ShmDriveTransport(const std::string& endpoint, uid_t own_uid)
    : endpoint_(endpoint), parsed_(parseShmEndpoint(endpoint)), own_uid_(own_uid) {
  socklen_t length = 0;
  const sockaddr_un addr = shmSocketAddress(parsed_.name, length);
  listen_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_ < 0) throw std::runtime_error("drive endpoint " + endpoint + ": no socket");
  if (::bind(listen_, reinterpret_cast<const sockaddr*>(&addr), length) != 0) {
    const int err = errno;
    ::close(listen_);
    throw std::runtime_error("drive endpoint " + endpoint +
                             (err == EADDRINUSE ? " is in use by " + holderOf(addr, length) +
                                                      ": stop it, or give this one another name"
                                                : ": " + std::string(std::strerror(err))));
  }
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u32 = 0;
  if (::listen(listen_, 8) != 0 || epoll_ < 0 || ::epoll_ctl(epoll_, EPOLL_CTL_ADD, listen_, &ev)) {
    ::close(listen_);
    if (epoll_ >= 0) ::close(epoll_);
    throw std::runtime_error("drive endpoint " + endpoint + ": " + std::strerror(errno));
  }
  DriveCodec codec;
  const auto bye = codec.encodeGoodbye();
  goodbye_.assign(bye.begin(), bye.end());
  rx_.resize(kShmMaxMessage);
  pending_refusal_ = "no connect packet within " + std::to_string(kPendingNs / 1'000'000) + " ms";
}

ShmDriveTransport::~ShmDriveTransport() {
  for (Connection& c : connections_) close(c);
  ::close(epoll_);
  ::close(listen_);
}

uint64_t ShmDriveTransport::skippedMessages() const {
  uint64_t n = closed_skipped_;
  for (const Connection& c : connections_) n += c.cursor.skipped;
  return n;
}

bool ShmDriveTransport::receive(Incoming& m, bool block) {
  if (take(m)) return true;
  if (!block) return false;
  const int64_t deadline = monotonicNs() + timeout_ns_;
  for (int64_t now = monotonicNs(); now < deadline; now = monotonicNs()) {
    // Asleep on one ring (the last peer heard from: the lease holder) for a millisecond at
    // most, then the sockets: a peer's death wakes no futex.
    const int64_t until = std::min(deadline, now + kSocketCheckNs);
    if (Connection* c = waitTarget()) {
      shmWait(c->mapping.get()->to_server, c->cursor, until, spinner_);
    } else {
      epoll_event ev{};
      (void)::epoll_wait(epoll_, &ev, 1, static_cast<int>((until - now + 999'999) / 1'000'000));
      next_socket_check_ = 0;
    }
    if (take(m)) return true;
  }
  return false;
}

bool ShmDriveTransport::take(Incoming& m) {
  if (takeFromRings(m)) return true;
  const int64_t now = monotonicNs();
  if (now < next_socket_check_) return false;
  next_socket_check_ = now + kSocketCheckNs;
  expirePending(now);  // first: a slot it frees may take a peer waiting to be accepted
  return checkSockets(m);
}

bool ShmDriveTransport::takeFromRings(Incoming& m) {
  for (size_t i = 0; i < kMaxConnections; ++i) {
    Connection& c = connections_[i];
    if (!c.open) continue;
    const long n = shmRead(c.mapping.get()->to_server, c.cursor, rx_, false);
    if (n >= 0) {
      last_from_ = i;
      m = {{{c.id.data(), c.id.size()}, false}, {rx_.data(), static_cast<size_t>(n)}};
      return true;
    }
    if (!c.closing) continue;
    gone_id_ = c.id;  // the connection goes now; its id must outlive it until the next receive
    close(c);
    m = {{{gone_id_.data(), gone_id_.size()}, false}, {goodbye_.data(), goodbye_.size()}};
    return true;
  }
  return false;
}

ShmDriveTransport::Connection* ShmDriveTransport::waitTarget() {
  if (connections_[last_from_].open) return &connections_[last_from_];
  for (Connection& c : connections_) {
    if (c.open) return &c;
  }
  return nullptr;
}

bool ShmDriveTransport::checkSockets(Incoming& m) {
  std::array<epoll_event, kMaxConnections + 1> events{};
  const int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 0);
  for (int k = 0; k < n; ++k) {
    const uint32_t tag = events[k].data.u32;
    if (tag == 0) {
      acceptAll();
    } else if (onSocket(connections_[tag - 1], m)) {
      next_socket_check_ = 0;  // the other events wait for the next receive
      return true;
    }
  }
  return false;
}

void ShmDriveTransport::expirePending(int64_t now) {
  for (Connection& c : connections_) {
    if (c.fd < 0 || c.open || now < c.connect_by) continue;
    pollfd p{c.fd, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0) continue;  // its packet (or end) came in time: onSocket's
    refuseAndForget(c, pending_refusal_);
  }
}

void ShmDriveTransport::acceptAll() {
  for (;;) {
    const int fd = ::accept4(listen_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    admit(fd);
  }
}

void ShmDriveTransport::admit(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0)
    return refuse(fd, "no credentials");
  const std::string why = shmPeerRefusal(cred.uid, own_uid_, parsed_.allow_uids);
  if (!why.empty()) return refuse(fd, why);
  for (size_t i = 0; i < kMaxConnections; ++i) {
    Connection& c = connections_[i];
    if (c.fd >= 0) continue;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.u32 = static_cast<uint32_t>(i + 1);
    if (::epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev) != 0) return refuse(fd, std::strerror(errno));
    const ShmConnectHeader greeting{kShmMagic, kShmTransportVersion, 0};
    (void)shmSendPacket(fd, {reinterpret_cast<const uint8_t*>(&greeting), sizeof greeting}, {}, -1);
    c.fd = fd;
    c.connect_by = monotonicNs() + kPendingNs;
    const uint64_t id = next_id_++;  // never reused: a new connection is never the old holder
    std::memcpy(c.id.data(), &id, sizeof id);
    return;
  }
  refuse(fd, "too many connections to " + endpoint_ + " (" + std::to_string(kMaxConnections) + ")");
}

void ShmDriveTransport::refuse(int fd, const std::string& why) {
  const ShmConnectHeader h{kShmMagic, kShmTransportVersion, 1};
  (void)shmSendPacket(fd, {reinterpret_cast<const uint8_t*>(&h), sizeof h},
                      {reinterpret_cast<const uint8_t*>(why.data()), why.size()}, -1);
  ::close(fd);
}

// A connection not yet open, refused and closed.
void ShmDriveTransport::refuseAndForget(Connection& c, const std::string& why) {
  const int fd = c.fd;
  ::epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
  c = Connection{};
  refuse(fd, why);
}

// The connect packet (a new peer's header and Hello), or the end of a peer.
bool ShmDriveTransport::onSocket(Connection& c, Incoming& m) {
  if (c.closing) return false;
  int fd = -1;
  const long n = shmReceivePacket(c.fd, rx_, fd);
  if (fd >= 0) ::close(fd);  // peers send none
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return false;
  if (n < 0 && errno == EMSGSIZE) {
    // A connect packet bigger than a Hello can be: refused, as ZeroMQ drops such a frame.
    if (!c.open)
      refuseAndForget(c, "a connect packet bigger than " + std::to_string(rx_.size()) + " bytes");
    return false;
  }
  if (n <= 0) {  // end of file or an error: the peer is gone
    if (c.open) {
      c.closing = true;
    } else {
      close(c);
    }
    return false;
  }
  if (c.open) return false;  // nothing else is sent on the socket
  return openConnection(c, n, m);
}

bool ShmDriveTransport::openConnection(Connection& c, long size, Incoming& m) {
  ShmConnectHeader h{};
  if (static_cast<size_t>(size) >= sizeof h) std::memcpy(&h, rx_.data(), sizeof h);
  if (h.magic != kShmMagic || h.version != kShmTransportVersion) {
    refuseAndForget(c, "shm drive transport version " + std::to_string(kShmTransportVersion) +
                           " here, the client's " + std::to_string(h.version));
    return false;
  }
  c.mapping = ShmMapping::create();
  c.cursor = {};
  c.open = true;
  c.reply_pending = true;  // the segment goes with the reply to this Hello (send)
  m = {{{c.id.data(), c.id.size()}, false},
       {rx_.data() + sizeof h, static_cast<size_t>(size) - sizeof h}};
  return true;
}

void ShmDriveTransport::close(Connection& c) {
  if (c.fd < 0) return;
  ::epoll_ctl(epoll_, EPOLL_CTL_DEL, c.fd, nullptr);
  ::close(c.fd);
  closed_skipped_ += c.cursor.skipped;
  c.mapping.reset();
  c = Connection{};
}

ShmDriveTransport::Connection* ShmDriveTransport::find(const Peer& peer) {
  if (peer.id.size() != sizeof(Connection::id)) return nullptr;
  for (Connection& c : connections_) {
    if (c.open && !c.closing && std::memcmp(c.id.data(), peer.id.data(), c.id.size()) == 0) {
      return &c;
    }
  }
  return nullptr;
}

SendStatus ShmDriveTransport::send(const Peer& to, std::span<const uint8_t> bytes) {
  Connection* c = find(to);
  if (c == nullptr) return SendStatus::kPeerGone;
  if (bytes.size() > kShmMaxMessage) return SendStatus::kQueueFull;  // dropped, counted
  if (c->reply_pending) {
    // The answer to the connect packet's Hello (handshake or refusal) travels with the
    // segment over the socket: in realtime, feedback every period would otherwise overwrite
    // it in the ring before a slow client reads it.
    c->reply_pending = false;
    const ShmConnectHeader ok{kShmMagic, kShmTransportVersion, 0};
    return shmSendPacket(c->fd, {reinterpret_cast<const uint8_t*>(&ok), sizeof ok}, bytes,
                         c->mapping.fd())
               ? SendStatus::kSent
               : SendStatus::kPeerGone;
  }
  shmWrite(c->mapping.get()->to_client, bytes);
  return SendStatus::kSent;
}

}  // namespace hil::drive
