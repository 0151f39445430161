#pragma once
// The controller's end of a co-located drive channel (shm://NAME, common/hil/drive/
// shm_endpoint.h): the server greets (or refuses) the connection, the Hello goes with the
// connect packet over the SEQPACKET socket, the server answers it with the shared segment
// and the handshake, and from then
// on commands and feedback move through its rings. The socket stays open: its end of file is how
// the drive server's death shows, within a millisecond of a wait (receive then returns kError).
#include <chrono>
#include <string>
#include <vector>

#include "hil/drive/shm_endpoint.h"
#include "hil/drive/shm_segment.h"
#include "hil/sdk/drive_link.h"
#include "hil/wire/drive_codec.h"

namespace hil::sdk {

class ShmDriveLink : public DriveLink {
 public:
  //! Parses `endpoint` (throws std::runtime_error naming it); connects in connect().
  explicit ShmDriveLink(const std::string& endpoint);
  ~ShmDriveLink() override;
  ShmDriveLink(const ShmDriveLink&) = delete;
  ShmDriveLink& operator=(const ShmDriveLink&) = delete;

  HandshakeInfo connect(const std::string& client_name, std::chrono::milliseconds timeout) override;
  //! In realtime the newest feedback waiting (older ones are counted in skippedFeedback).
  ReceiveStatus receive(DriveFeedbackFrame& feedback, WireError& error,
                        std::chrono::milliseconds timeout) override;
  bool send(const DriveCommandFrame& command) override;
  void goodbye() override;
  uint64_t skippedFeedback() const { return cursor_.skipped; }

 private:
  //! One connection and Hello, answered within `timeout`.
  HandshakeInfo hello(const std::string& name, std::chrono::milliseconds timeout);
  //! The handshake (or refusal) of `n` bytes after the segment packet's header in rx_.
  HandshakeInfo decodeHandshake(long n);
  //! The next message into rx_ (its size), or -1 on timeout or when the server is gone.
  long next(std::chrono::milliseconds timeout, bool newest);
  bool serverGone();
  bool socketSaysGone(int64_t now);

  std::string endpoint_;
  drive::ShmEndpoint parsed_;
  drive::ShmSpinner spinner_{parsed_.spin_ns, true};  // the server stays, the client moves
  int fd_ = -1;
  bool gone_ = false;
  int64_t socket_checked_ns_ = 0;  // when serverGone() last asked the socket
  bool drain_backlog_ = false;
  drive::ShmMapping mapping_;
  drive::ShmCursor cursor_;
  DriveCodec codec_;
  std::vector<uint8_t> rx_;
  HandshakeInfo scratch_handshake_;
  DriveFeedbackFrame scratch_feedback_;
};

}  // namespace hil::sdk
