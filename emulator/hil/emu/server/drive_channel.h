#pragma once
// The drive channel's server end (ZeroMQ ROUTER): handshake and lease, command
// validation, feedback. One controller holds the lease at a time; a second one is
// refused with the holder's name until the holder has been silent for a second.
#include <array>
#include <chrono>
#include <string>
#include <zmq.hpp>

#include "hil/emu/server/emulator_core.h"
#include "hil/emu/server/event_log.h"
#include "hil/emu/server/telemetry.h"
#include "hil/net/router_peer.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"

namespace hil::emu {

class DriveChannel {
 public:
  DriveChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
               Telemetry& telemetry, const net::Security& security = {});

  // Lease, watchdog and restart events are posted here (null: not logged).
  void setEventLog(EventLog* events) { events_ = events; }
  zmq::socket_t& socket() { return socket_; }
  const std::string& endpoint() const { return endpoint_; }
  // Handles every message waiting. In lockstep a valid command advances the emulator
  // by one period and its feedback goes straight back. With `block`, waits up to the
  // socket's receive timeout for the first message. Returns how many it handled.
  size_t drain(bool block = false);
  // Realtime: the feedback of the period just run, to the lease holder.
  void publishFeedback();

  bool connected() const { return lease_size_ > 0; }
  const std::string& controllerName() const { return lease_name_; }
  uint64_t malformed() const { return malformed_; }
  uint64_t droppedReplies() const { return dropped_replies_; }
  const std::array<uint64_t, kErrorCodeCount>& errorsSent() const { return errors_sent_; }

 private:
  void handle(const zmq::message_t& id, const zmq::message_t& body, bool req_envelope);
  void handleHello(const zmq::message_t& id, bool req_envelope);
  void handleCommand(const zmq::message_t& id, const zmq::message_t& body, bool req_envelope);
  void reply(const zmq::message_t& id, std::span<const uint8_t> bytes, bool req_envelope);
  void replyError(const zmq::message_t& id, const WireError& e, bool req_envelope);
  bool isLeaseHolder(const zmq::message_t& id) const;
  void dropLease();
  void post(EventKind kind);
  // A lease-held refusal: who holds it and when it frees.
  std::string leaseHeldText(std::chrono::steady_clock::time_point now) const;
  void endLeaseIfTripped();
  bool endLeaseIfRestarted(const zmq::message_t& id, bool req_envelope);

  EmulatorCore& core_;
  Telemetry& telemetry_;
  DriveCodec codec_;
  zmq::socket_t socket_;
  std::string endpoint_;
  std::array<uint8_t, 256> lease_id_{};
  size_t lease_size_ = 0;
  bool lease_req_envelope_ = false;
  std::string lease_name_;
  std::chrono::steady_clock::time_point lease_seen_{};
  EventLog* events_ = nullptr;
  uint64_t malformed_ = 0;
  uint64_t dropped_replies_ = 0;
  std::array<uint64_t, kErrorCodeCount> errors_sent_{};
  // Scratch frames, reused so that the cycle does not allocate.
  net::PeerMessage incoming_;
  DriveCommandFrame command_;
  HelloInfo hello_;
  WireError error_;
};

}  // namespace hil::emu
