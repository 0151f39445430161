#include "hil/emu/server/drive_channel.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "hil/net/router_peer.h"
#include "hil/net/socket_factory.h"

namespace hil::emu {
namespace {
constexpr auto kLeaseIdle = std::chrono::seconds(1);
}

DriveChannel::DriveChannel(zmq::context_t& ctx, const std::string& endpoint, EmulatorCore& core,
                           Telemetry& telemetry, const net::Security& security)
    : core_(core),
      telemetry_(telemetry),
      socket_(net::makeSocket(ctx, zmq::socket_type::router, net::driveLimits(), security)),
      endpoint_(endpoint) {
  net::bindOrThrow(socket_, endpoint, "drive", security);
}

bool DriveChannel::isLeaseHolder(const zmq::message_t& id) const {
  return lease_size_ > 0 && id.size() == lease_size_ &&
         std::memcmp(id.data(), lease_id_.data(), lease_size_) == 0;
}

void DriveChannel::post(EventKind kind) {
  if (events_) events_->post(kind, core_.state().step, lease_name_);
}

void DriveChannel::dropLease() {
  lease_size_ = 0;
  lease_name_.clear();
}

std::string DriveChannel::leaseHeldText(std::chrono::steady_clock::time_point now) const {
  const double idle_s = std::chrono::duration<double>(now - lease_seen_).count();
  const double left_s = std::max(0.0, std::chrono::duration<double>(kLeaseIdle).count() - idle_s);
  char when[160];
  std::snprintf(when, sizeof when,
                "; it frees at that controller's Goodbye, or after %.1f s without its commands "
                "(in %.2f s if it stays silent)",
                std::chrono::duration<double>(kLeaseIdle).count(), left_s);
  return "the drive channel is leased to controller '" + lease_name_ + "'" + when;
}

void DriveChannel::reply(const zmq::message_t& id, std::span<const uint8_t> bytes,
                         bool req_envelope) {
  switch (net::replyToPeer(socket_, id, req_envelope, bytes.data(), bytes.size())) {
    case net::ReplyStatus::kSent:
      break;
    case net::ReplyStatus::kQueueFull:
      // A controller that does not read its feedback loses frames, not its lease (the
      // watchdog judges it by its commands).
      ++dropped_replies_;
      break;
    case net::ReplyStatus::kPeerGone:
      if (!isLeaseHolder(id)) break;
      post(EventKind::kLeaseReleased);
      dropLease();
      break;
  }
}

void DriveChannel::replyError(const zmq::message_t& id, const WireError& e, bool req_envelope) {
  const auto code = static_cast<size_t>(e.code);
  ++errors_sent_[code < kErrorCodeCount ? code : 0];
  reply(id, codec_.encodeError(e), req_envelope);
}

size_t DriveChannel::drain(bool block) {
  for (size_t handled = 0;; ++handled) {
    const auto flags = handled == 0 && block ? zmq::recv_flags::none : zmq::recv_flags::dontwait;
    if (!net::receiveFromPeer(socket_, incoming_, flags)) return handled;
    handle(incoming_.id, incoming_.body, incoming_.req_envelope);
  }
}

void DriveChannel::handle(const zmq::message_t& id, const zmq::message_t& body, bool req_envelope) {
  const ControllerMessageKind kind =
      codec_.decodeControllerMessage(body.data(), body.size(), command_, hello_, error_);
  switch (kind) {
    case ControllerMessageKind::kInvalid:
      ++malformed_;
      replyError(id, error_, req_envelope);
      return;
    case ControllerMessageKind::kHello:
      return handleHello(id, req_envelope);
    case ControllerMessageKind::kGoodbye:
      if (isLeaseHolder(id)) {
        core_.beginSession();  // drives off
        telemetry_.onDrive(DriveEventKind::kGoodbye, lease_name_, nullptr, {});
        post(EventKind::kLeaseReleased);
        dropLease();
      }
      return;
    case ControllerMessageKind::kCommand:
      return handleCommand(id, body, req_envelope);
  }
}

void DriveChannel::handleHello(const zmq::message_t& id, bool req_envelope) {
  const auto now = std::chrono::steady_clock::now();
  if (hello_.protocol_version != kProtocolVersion) {
    return replyError(id,
                      {ErrorCode::kProtocolMismatch,
                       "emulator speaks drive protocol " + std::to_string(kProtocolVersion) +
                           ", client " + std::to_string(hello_.protocol_version)},
                      req_envelope);
  }
  if (lease_size_ > 0 && !isLeaseHolder(id) && now - lease_seen_ < kLeaseIdle) {
    return replyError(id, {ErrorCode::kLeaseHeld, leaseHeldText(now)}, req_envelope);
  }
  if (id.size() > lease_id_.size()) {
    return replyError(id, {ErrorCode::kInvalidArgument, "peer identity too long"}, req_envelope);
  }
  if (lease_size_ > 0 && !isLeaseHolder(id)) post(EventKind::kLeaseExpired);
  std::memcpy(lease_id_.data(), id.data(), id.size());
  lease_size_ = id.size();
  lease_req_envelope_ = req_envelope;
  lease_name_ = hello_.client_name.empty() ? "unnamed" : hello_.client_name;
  lease_seen_ = now;
  core_.beginSession();
  telemetry_.onDrive(DriveEventKind::kHello, lease_name_, nullptr, {});
  post(EventKind::kLeaseGranted);
  reply(id, codec_.encodeHandshake(core_.handshake()), req_envelope);
  // The first feedback (sequence 0) lets every controller loop start with a read.
  if (!req_envelope) reply(id, codec_.encodeFeedback(core_.feedback()), req_envelope);
}

void DriveChannel::handleCommand(const zmq::message_t& id, const zmq::message_t& body,
                                 bool req_envelope) {
  if (!isLeaseHolder(id)) {
    return replyError(id,
                      {lease_size_ > 0 ? ErrorCode::kLeaseHeld : ErrorCode::kNotConnected,
                       lease_size_ > 0 ? leaseHeldText(std::chrono::steady_clock::now())
                                       : "send a Hello before drive commands"},
                      req_envelope);
  }
  lease_seen_ = std::chrono::steady_clock::now();
  if (!core_.validate(command_, error_)) {
    core_.countRejected();
    telemetry_.onDrive(DriveEventKind::kRejected, lease_name_, &error_,
                       {static_cast<const uint8_t*>(body.data()), body.size()});
    replyError(id, error_, req_envelope);
    endLeaseIfTripped();  // lockstep: rejected commands are what the watchdog counts
    return;
  }
  core_.latch(command_);
  if (core_.config().timing_mode != TimingMode::kLockstep) return;
  const DriveFeedbackFrame& fb = core_.advance();
  if (!endLeaseIfRestarted(id, req_envelope)) reply(id, codec_.encodeFeedback(fb), req_envelope);
  telemetry_.onPeriod();  // after the reply: observers never delay the controller
  endLeaseIfTripped();
}

void DriveChannel::publishFeedback() {
  if (lease_size_ == 0) {
    (void)core_.takeRestart();
    return;
  }
  zmq::message_t id(lease_id_.data(), lease_size_);
  if (endLeaseIfRestarted(id, lease_req_envelope_)) return;
  reply(id, codec_.encodeFeedback(core_.feedback()), lease_req_envelope_);
  endLeaseIfTripped();
}

// After an emulator.restart fault the drive interface has forgotten the controller: it
// answers with NOT_CONNECTED instead of feedback, and only a new Hello is served.
bool DriveChannel::endLeaseIfRestarted(const zmq::message_t& id, bool req_envelope) {
  if (!core_.takeRestart() || lease_size_ == 0) return false;
  telemetry_.onDrive(DriveEventKind::kRestart, lease_name_, nullptr, {});
  post(EventKind::kRestart);
  replyError(id,
             {ErrorCode::kNotConnected,
              "the drive interface restarted (emulator.restart): drives off, send Hello"},
             req_envelope);
  dropLease();
  return true;
}

// A watchdog trip ends the lease once the controller has had the feedback that says so.
// The fault stays latched: the next controller's handshake reports it, and the drives
// stay off until a command with fault_reset.
void DriveChannel::endLeaseIfTripped() {
  if (!core_.takeWatchdogTrip() || lease_size_ == 0) return;
  telemetry_.onDrive(DriveEventKind::kWatchdog, lease_name_, nullptr, {});
  post(EventKind::kWatchdog);
  dropLease();
}

}  // namespace hil::emu
