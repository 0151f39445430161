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
#include "hil/wire/channel_header.h"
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
  // A deep backlog: a burst of connects waits to be accepted (and refused, if it must be,
  // in words) instead of failing a non-blocking connect() with EAGAIN.
  if (::listen(listen_, SOMAXCONN) != 0 || epoll_ < 0 ||
      ::epoll_ctl(epoll_, EPOLL_CTL_ADD, listen_, &ev)) {
    ::close(listen_);
    if (epoll_ >= 0) ::close(epoll_);
    throw std::runtime_error("drive endpoint " + endpoint + ": " + std::strerror(errno));
  }
  DriveCodec codec;
  const auto bye = codec.encodeGoodbye();
  goodbye_.assign(bye.begin(), bye.end());
  rx_.resize(kShmMaxMessage);
  silent_refusal_ = "no connect packet within " + std::to_string(kLeaselessNs / 1'000'000) + " ms";
  evicted_refusal_ = "no connect packet yet, and a newer connection needed the slot (all " +
                     std::to_string(kMaxConnections) + " taken)";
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
  // A connect packet whose message the server did not answer was no Hello (a Goodbye,
  // say): nothing is pending past the message it came with.
  for (Connection& c : connections_) {
    if (c.hello_pending) refuseAndForget(c, "the connect packet's message was not a Hello");
  }
  if (takeFromRings(m)) return true;
  const int64_t now = monotonicNs();
  if (now < next_socket_check_) return false;
  next_socket_check_ = now + kSocketCheckNs;
  expireLeaseless(now);  // first: a slot it frees may take a peer waiting to be accepted
  return checkSockets(m);
}

bool ShmDriveTransport::takeFromRings(Incoming& m) {
  for (size_t i = 0; i < kMaxConnections; ++i) {
    Connection& c = connections_[i];
    if (!c.open) continue;
    const long n = shmRead(c.mapping.get()->to_server, c.cursor, rx_, false);
    if (n >= 0) {
      last_from_ = i;
      m = {{{c.id.data(), c.id.size()}},
           channelHeader(Channel::kDrive),
           {rx_.data(), static_cast<size_t>(n)}};
      return true;
    }
    if (!c.closing) continue;
    gone_id_ = c.id;  // the connection goes now; its id must outlive it until the next receive
    close(c);
    m = {{{gone_id_.data(), gone_id_.size()}},
         channelHeader(Channel::kDrive),
         {goodbye_.data(), goodbye_.size()}};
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

// No lease for kLeaselessNs: a peer that never sent its connect packet is refused, one
// whose lease ended a second ago (a Goodbye without an exit, a watchdog trip, a lease
// taken over) is closed; its peer sees the end of file.
void ShmDriveTransport::expireLeaseless(int64_t now) {
  for (Connection& c : connections_) {
    if (c.fd < 0 || c.leased || c.closing || now - c.leaseless_since < kLeaselessNs) continue;
    if (c.greeted) {
      pollfd p{c.fd, POLLIN, 0};
      if (::poll(&p, 1, 0) > 0) continue;  // its packet (or end) came in time: onSocket's
      refuseAndForget(c, silent_refusal_);
    } else if (c.open) {
      close(c);
    }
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
  Connection* c = freeSlot();
  if (c == nullptr) {
    return refuse(
        fd, "too many connections to " + endpoint_ + " (" + std::to_string(kMaxConnections) + ")");
  }
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.u32 = static_cast<uint32_t>(c - connections_.data() + 1);
  if (::epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev) != 0) return refuse(fd, std::strerror(errno));
  const ShmConnectHeader greeting{kShmMagic, kShmTransportVersion, kShmAccepted};
  (void)shmSendPacket(fd, {reinterpret_cast<const uint8_t*>(&greeting), sizeof greeting}, {}, -1);
  c->fd = fd;
  c->greeted = true;
  c->leaseless_since = monotonicNs();
  const uint64_t id = next_id_++;  // never reused: a new connection is never the old holder
  std::memcpy(c->id.data(), &id, sizeof id);
}

// A free slot, else the one of the oldest connection that has sent nothing yet (a
// stranger holds no slot against a newer peer): it is refused. Null when every slot is
// open or its connect packet is waiting to be read.
ShmDriveTransport::Connection* ShmDriveTransport::freeSlot() {
  Connection* oldest = nullptr;
  for (Connection& c : connections_) {
    if (c.fd < 0) return &c;
    if (!c.greeted) continue;
    pollfd p{c.fd, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0) continue;
    if (oldest == nullptr || c.leaseless_since < oldest->leaseless_since) oldest = &c;
  }
  if (oldest != nullptr) refuseAndForget(*oldest, evicted_refusal_);
  return oldest;
}

void ShmDriveTransport::refuse(int fd, const std::string& why) {
  const ShmConnectHeader h{kShmMagic, kShmTransportVersion, kShmRefusedText};
  (void)shmSendPacket(fd, {reinterpret_cast<const uint8_t*>(&h), sizeof h},
                      {reinterpret_cast<const uint8_t*>(why.data()), why.size()}, -1);
  closeRead(fd);
}

// Closed with nothing left unread: a socket closed on unread packets resets the peer's
// end (ECONNRESET), and the peer would lose the refusal sent just before.
void ShmDriveTransport::closeRead(int fd) {
  std::array<uint8_t, 64> scratch;  // not rx_: it may hold the message being handled
  for (int k = 0; k < 16; ++k) {    // bounded: a peer that keeps sending cannot hold the loop
    int passed = -1;
    const long n = shmReceivePacket(fd, scratch, passed);
    if (passed >= 0) ::close(passed);
    if (n == 0 || (n < 0 && errno != EMSGSIZE)) break;
  }
  ::close(fd);
}

// A connection without a segment, refused and closed.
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
    if (c.greeted)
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
  if (!c.greeted) return false;  // nothing else is sent on the socket
  return takeHello(c, n, m);
}

// The connect packet's Hello goes to the server; its answer (answerHello) decides whether
// the connection opens.
bool ShmDriveTransport::takeHello(Connection& c, long size, Incoming& m) {
  ShmConnectHeader h{};
  if (static_cast<size_t>(size) >= sizeof h) std::memcpy(&h, rx_.data(), sizeof h);
  if (h.magic != kShmMagic || h.version != kShmTransportVersion) {
    refuseAndForget(c, "shm drive transport version " + std::to_string(kShmTransportVersion) +
                           " here, the client's " + std::to_string(h.version));
    return false;
  }
  if (static_cast<size_t>(size) == sizeof h) {
    refuseAndForget(c, "a connect packet without a Hello (the Hello follows its header)");
    return false;
  }
  c.greeted = false;
  c.hello_pending = true;
  m = {{{c.id.data(), c.id.size()}},
       channelHeader(Channel::kDrive),
       {rx_.data() + sizeof h, static_cast<size_t>(size) - sizeof h}};
  return true;
}

// The server's answer to the connect packet's Hello travels over the socket: with the
// segment when it granted the lease (in realtime, feedback every period would otherwise
// overwrite the handshake in the ring before a slow client reads it), else alone, and the
// connection closes.
SendStatus ShmDriveTransport::answerHello(Connection& c, std::span<const uint8_t> reply) {
  c.hello_pending = false;
  if (!c.leased) {
    const ShmConnectHeader no{kShmMagic, kShmTransportVersion, kShmRefusedReply};
    (void)shmSendPacket(c.fd, {reinterpret_cast<const uint8_t*>(&no), sizeof no}, reply, -1);
    const int fd = c.fd;
    ::epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
    c = Connection{};
    closeRead(fd);
    return SendStatus::kSent;
  }
  c.mapping = ShmMapping::create();
  c.cursor = {};
  c.open = true;
  const ShmConnectHeader ok{kShmMagic, kShmTransportVersion, kShmAccepted};
  return shmSendPacket(c.fd, {reinterpret_cast<const uint8_t*>(&ok), sizeof ok}, reply,
                       c.mapping.fd())
             ? SendStatus::kSent
             : SendStatus::kPeerGone;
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
    if ((c.open || c.hello_pending) && !c.closing &&
        std::memcmp(c.id.data(), peer.id.data(), c.id.size()) == 0) {
      return &c;
    }
  }
  return nullptr;
}

SendStatus ShmDriveTransport::send(const Peer& to, std::span<const uint8_t> bytes) {
  Connection* c = find(to);
  if (c == nullptr) return SendStatus::kPeerGone;
  if (bytes.size() > kShmMaxMessage) return SendStatus::kQueueFull;  // dropped, counted
  if (c->hello_pending) return answerHello(*c, bytes);
  shmWrite(c->mapping.get()->to_client, bytes);
  return SendStatus::kSent;
}

void ShmDriveTransport::onLease(const Peer& peer, bool held) {
  Connection* c = find(peer);
  if (c == nullptr) return;
  c->leased = held;
  if (!held) c->leaseless_since = monotonicNs();
}

}  // namespace hil::drive
