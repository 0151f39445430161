#pragma once
// The drive server's co-located transport (shm://NAME, see shm_endpoint.h): peers connect
// over an abstract SOCK_SEQPACKET socket, are admitted by user id (SO_PEERCRED), and then
// exchange messages through a shared segment per connection (ShmRing each way). Only the
// way bytes move differs from ZeroMQ: the DriveServer above it is the same.
//
// The socket stays open for the connection's life: its end of file (or EPOLLHUP) is how a
// peer's death shows, and the transport then hands the server a Goodbye from that peer,
// so a killed controller frees the lease at once. Sockets are looked at every millisecond
// at most (one epoll_wait), the rings on every receive. A peer that has not sent its connect
// packet within kPendingNs of its accept is refused and closed: silent connections cannot
// hold the peer slots.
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

 private:
  static constexpr size_t kMaxConnections = 8;
  static constexpr int64_t kPendingNs = 1'000'000'000;  // accept to connect packet, at most
  struct Connection {
    int fd = -1;
    bool open = false;           // connect packet taken, segment made
    bool reply_pending = false;  // the segment not yet handed over (with the first reply)
    bool closing = false;        // end of file seen: what is left in its ring, then a Goodbye
    int64_t connect_by = 0;      // monotonicNs by which a pending one sends its connect packet
    std::array<uint8_t, 8> id{};
    ShmMapping mapping;
    ShmCursor cursor;
  };

  bool take(Incoming& m);
  bool takeFromRings(Incoming& m);
  bool checkSockets(Incoming& m);
  void acceptAll();
  void expirePending(int64_t now);
  void admit(int fd);
  bool onSocket(Connection& c, Incoming& m);
  bool openConnection(Connection& c, long size, Incoming& m);
  void refuse(int fd, const std::string& why);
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
  std::string pending_refusal_;   // built once: refusing a silent peer allocates nothing
};

}  // namespace hil::drive
