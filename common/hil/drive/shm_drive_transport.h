#pragma once
// The drive server's co-located transport (shm://NAME, see shm_endpoint.h): peers connect
// over an abstract SOCK_SEQPACKET socket, are admitted by user id (SO_PEERCRED), and then
// exchange messages through a shared segment per connection (ShmRing each way). Only the
// way bytes move differs from ZeroMQ: the DriveServer above it is the same.
//
// The socket stays open for the connection's life: its end of file (or EPOLLHUP) is how a
// peer's death shows, and the transport then hands the server a Goodbye from that peer,
// so a killed controller frees the lease at once. Sockets are looked at every millisecond
// at most (one epoll_wait), the rings on every receive. No stranger holds a peer slot: a
// connection gets its segment only with the handshake to an accepted Hello; one whose
// connect packet is not a Hello, or whose Hello is refused, is answered and closed at once;
// one that sends no connect packet within kLeaselessNs of its accept, or holds no lease for
// that long, is closed; and when every slot is taken, a new connection takes the slot of
// the oldest one that has not sent its connect packet.
#include <sys/types.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/drive/drive_transport.h"
#include "hil/drive/shm_endpoint.h"
#include "hil/drive/shm_segment.h"

namespace hil::drive {

class ShmDriveTransport : public DriveTransport {
 public:
  //! Binds `endpoint` (shm://...); throws std::runtime_error naming it when it is in use
  //! or does not parse. `own_uid` is the user admitted besides the allow-list.
  explicit ShmDriveTransport(const std::string& endpoint, uid_t own_uid = ::getuid());
  ~ShmDriveTransport() override;
  ShmDriveTransport(const ShmDriveTransport&) = delete;
  ShmDriveTransport& operator=(const ShmDriveTransport&) = delete;

  const std::string& endpoint() const { return endpoint_; }
  //! Readable on a connect or a disconnect: what to poll while no controller runs.
  int pollFd() const { return epoll_; }
  //! How long a blocking receive waits (the daemon's 10 ms).
  void setReceiveTimeout(std::chrono::milliseconds t) { timeout_ns_ = t.count() * 1'000'000; }
  //! Commands overwritten before they were read (a peer writing faster than the server reads).
  uint64_t skippedMessages() const;

  bool receive(Incoming& message, bool block) override;
  SendStatus send(const Peer& to, std::span<const uint8_t> bytes) override;
  void onLease(const Peer& peer, bool held) override;

  static constexpr size_t kMaxConnections = 8;
  //! Accept to connect packet, and any time without the lease, at most.
  static constexpr int64_t kLeaselessNs = 1'000'000'000;

 private:
  struct Connection {
    int fd = -1;
    bool greeted = false;         // greeting sent, no connect packet yet
    bool hello_pending = false;   // its Hello handed to the server, the answer not yet sent
    bool open = false;            // Hello accepted, segment handed over
    bool leased = false;          // holds the drive server's lease
    bool closing = false;         // end of file seen: what is left in its ring, then a Goodbye
    int64_t leaseless_since = 0;  // monotonicNs since which it has had no lease
    std::array<uint8_t, 8> id{};
    ShmMapping mapping;
    ShmCursor cursor;
  };

  bool take(Incoming& m);
  bool takeFromRings(Incoming& m);
  bool checkSockets(Incoming& m);
  void acceptAll();
  void expireLeaseless(int64_t now);
  void admit(int fd);
  Connection* freeSlot();
  bool onSocket(Connection& c, Incoming& m);
  bool takeHello(Connection& c, long size, Incoming& m);
  SendStatus answerHello(Connection& c, std::span<const uint8_t> reply);
  void refuse(int fd, const std::string& why);
  void closeRead(int fd);
  void refuseAndForget(Connection& c, const std::string& why);
  void close(Connection& c);
  Connection* find(const Peer& peer);
  Connection* waitTarget();

  std::string endpoint_;
  ShmEndpoint parsed_;
  ShmSpinner spinner_{parsed_.spin_ns};
  uid_t own_uid_;
  int listen_ = -1;
  int epoll_ = -1;
  int64_t timeout_ns_ = 10'000'000;
  int64_t next_socket_check_ = 0;
  uint64_t next_id_ = 1;
  size_t last_from_ = 0;
  uint64_t closed_skipped_ = 0;
  std::array<Connection, kMaxConnections> connections_;
  std::array<uint8_t, 8> gone_id_{};
  std::vector<uint8_t> goodbye_;  // a peer's death reads as its Goodbye
  std::vector<uint8_t> rx_;       // the message handed out, until the next receive
  std::string silent_refusal_;    // built once: refusing a silent peer allocates nothing
  std::string evicted_refusal_;
};

}  // namespace hil::drive
