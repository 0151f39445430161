#pragma once
// The drive channel's server logic, shared by hil-emulator and hil-bridge: handshake and
// lease, command dispatch to the back end (which validates), error replies, feedback.
// One controller holds the lease at a time; a second one is refused with the holder's
// name until the holder has been silent for a second. It knows neither the transport
// (DriveTransport) nor what the drives are (DriveBackend).
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "hil/drive/drive_backend.h"
#include "hil/drive/drive_transport.h"
#include "hil/drive/event_log.h"
#include "hil/wire/drive_codec.h"

namespace hil::drive {

class DriveServer {
 public:
  //! `server_name` names this side in refusals ("emulator", "bridge").
  DriveServer(DriveTransport& transport, DriveBackend& backend,
              std::string server_name = "emulator");

  //! Lease, watchdog and restart events are posted here (null: not logged).
  void setEventLog(EventLog* events) { events_ = events; }
  //! Told of drive events and of every period served (null: nobody).
  void setObserver(DriveObserver* observer) { observer_ = observer; }
  //! Handles every message waiting. In lockstep a valid command advances the back end
  //! by one period and its feedback goes straight back. With `block`, waits up to the
  //! transport's timeout for the first message. Returns how many it handled.
  size_t drain(bool block = false);
  //! Realtime: the feedback of the period just run, to the lease holder.
  void publishFeedback();

  bool connected() const { return lease_size_ > 0; }
  const std::string& controllerName() const { return lease_name_; }
  uint64_t malformed() const { return malformed_; }
  uint64_t droppedReplies() const { return dropped_replies_; }
  const std::array<uint64_t, kErrorCodeCount>& errorsSent() const { return errors_sent_; }

 private:
  void handle(const Incoming& m);
  void handleHello(const Peer& peer);
  void handleCommand(const Incoming& m);
  void reply(const Peer& peer, std::span<const uint8_t> bytes);
  void replyError(const Peer& peer, const WireError& e);
  bool isLeaseHolder(const Peer& peer) const;
  Peer leaseHolder() const { return {{lease_id_.data(), lease_size_}, lease_req_envelope_}; }
  void dropLease();
  void post(EventKind kind);
  void observe(DriveEventKind kind, const WireError* error = nullptr,
               std::span<const uint8_t> raw = {});
  // A lease-held refusal: who holds it and when it frees.
  std::string leaseHeldText(std::chrono::steady_clock::time_point now) const;
  void endLeaseIfTripped();
  bool endLeaseIfRestarted(const Peer& peer);
  void endLeaseIfGone();
  void endLeaseAsAtGoodbye();

  DriveTransport& transport_;
  DriveBackend& backend_;
  std::string server_name_;
  DriveCodec codec_;
  std::array<uint8_t, 256> lease_id_{};
  size_t lease_size_ = 0;
  bool lease_req_envelope_ = false;
  std::string lease_name_;
  std::chrono::steady_clock::time_point lease_seen_{};
  EventLog* events_ = nullptr;
  DriveObserver* observer_ = nullptr;
  uint64_t malformed_ = 0;
  uint64_t dropped_replies_ = 0;
  bool holder_gone_ = false;  // a reply found the lease holder gone: ended after the message
  std::array<uint64_t, kErrorCodeCount> errors_sent_{};
  // Scratch frames, reused so that the cycle does not allocate.
  Incoming incoming_;
  DriveCommandFrame command_;
  HelloInfo hello_;
  WireError error_;
};

}  // namespace hil::drive
