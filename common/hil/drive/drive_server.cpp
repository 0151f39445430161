#include "hil/drive/drive_server.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "hil/wire/channel_header.h"

namespace hil::drive {
namespace {
constexpr auto kLeaseIdle = std::chrono::seconds(1);
}

DriveServer::DriveServer(DriveTransport& transport, DriveBackend& backend, std::string server_name)
    : transport_(transport), backend_(backend), server_name_(std::move(server_name)) {}

bool DriveServer::isLeaseHolder(const Peer& peer) const {
  return lease_size_ > 0 && peer.id.size() == lease_size_ &&
         std::memcmp(peer.id.data(), lease_id_.data(), lease_size_) == 0;
}

void DriveServer::post(EventKind kind) {
  if (events_) events_->post(kind, backend_.periodCount(), lease_name_);
}

void DriveServer::observe(DriveEventKind kind, const WireError* error,
                          std::span<const uint8_t> raw) {
  if (observer_) observer_->onDrive(kind, lease_name_, error, raw);
}

void DriveServer::dropLease() {
  if (lease_size_ > 0) transport_.onLease(leaseHolder(), false);
  lease_size_ = 0;
  lease_name_.clear();
}

std::string DriveServer::leaseHeldText(std::chrono::steady_clock::time_point now) const {
  const double idle_s = std::chrono::duration<double>(now - lease_seen_).count();
  const double left_s = std::max(0.0, std::chrono::duration<double>(kLeaseIdle).count() - idle_s);
  char when[160];
  std::snprintf(when, sizeof when,
                "; it frees at that controller's Goodbye, or after %.1f s without its commands "
                "(in %.2f s if it stays silent)",
                std::chrono::duration<double>(kLeaseIdle).count(), left_s);
  return "the drive channel is leased to controller '" + lease_name_ + "'" + when;
}

void DriveServer::reply(const Peer& peer, std::span<const uint8_t> bytes) {
  switch (transport_.send(peer, bytes)) {
    case SendStatus::kSent:
      break;
    case SendStatus::kQueueFull:
      // A controller that does not read its feedback loses frames, not its lease (the
      // watchdog judges it by its commands).
      ++dropped_replies_;
      break;
    case SendStatus::kPeerGone:
      if (isLeaseHolder(peer)) holder_gone_ = true;
      break;
  }
}

void DriveServer::endLeaseAsAtGoodbye() {
  backend_.beginSession();  // drives off
  observe(DriveEventKind::kGoodbye);
  post(EventKind::kLeaseReleased);
  dropLease();
}

// A lease holder that vanished sent no Goodbye: its lease ends as at one, after the
// message being handled (so a recording holds that period, then the Goodbye).
void DriveServer::endLeaseIfGone() {
  if (!holder_gone_) return;
  holder_gone_ = false;
  if (lease_size_ > 0) endLeaseAsAtGoodbye();
}

void DriveServer::replyError(const Peer& peer, const WireError& e) {
  const auto code = static_cast<size_t>(e.code);
  ++errors_sent_[code < kErrorCodeCount ? code : 0];
  reply(peer, codec_.encodeError(e));
}

size_t DriveServer::drain(bool block) {
  for (size_t handled = 0;; ++handled) {
    if (!transport_.receive(incoming_, handled == 0 && block)) return handled;
    handle(incoming_);
    endLeaseIfGone();
  }
}

void DriveServer::handle(const Incoming& m) {
  // The channel first: a session request is never decoded as a drive message.
  if (const HeaderCheck h = checkHeader(Channel::kDrive, m.header); h != HeaderCheck::kOk) {
    ++malformed_;
    return replyError(m.peer, headerRefusal(Channel::kDrive, h, "hil-" + server_name_));
  }
  if (m.extra_frames) {
    ++malformed_;
    return replyError(
        m.peer, {ErrorCode::kMalformed, "a drive message is two frames: the header and the body"});
  }
  const ControllerMessageKind kind =
      codec_.decodeControllerMessage(m.body.data(), m.body.size(), command_, hello_, error_);
  switch (kind) {
    case ControllerMessageKind::kInvalid:
      ++malformed_;
      replyError(m.peer, error_);
      return;
    case ControllerMessageKind::kHello:
      return handleHello(m.peer);
    case ControllerMessageKind::kGoodbye:
      if (isLeaseHolder(m.peer)) endLeaseAsAtGoodbye();
      return;
    case ControllerMessageKind::kCommand:
      return handleCommand(m);
  }
}

void DriveServer::handleHello(const Peer& peer) {
  const auto now = std::chrono::steady_clock::now();
  if (hello_.protocol_version != kProtocolVersion) {
    return replyError(
        peer, {ErrorCode::kProtocolMismatch, server_name_ + " speaks drive protocol " +
                                                 std::to_string(kProtocolVersion) + ", client " +
                                                 std::to_string(hello_.protocol_version)});
  }
  if (lease_size_ > 0 && !isLeaseHolder(peer) && now - lease_seen_ < kLeaseIdle) {
    return replyError(peer, {ErrorCode::kLeaseHeld, leaseHeldText(now)});
  }
  if (peer.id.size() > lease_id_.size()) {
    return replyError(peer, {ErrorCode::kInvalidArgument, "peer identity too long"});
  }
  if (lease_size_ > 0 && !isLeaseHolder(peer)) {
    post(EventKind::kLeaseExpired);
    transport_.onLease(leaseHolder(), false);
  }
  std::memcpy(lease_id_.data(), peer.id.data(), peer.id.size());
  lease_size_ = peer.id.size();
  lease_req_envelope_ = peer.req_envelope;
  lease_name_ = hello_.client_name.empty() ? "unnamed" : hello_.client_name;
  lease_seen_ = now;
  transport_.onLease(peer, true);
  backend_.beginSession();
  observe(DriveEventKind::kHello);
  post(EventKind::kLeaseGranted);
  reply(peer, codec_.encodeHandshake(backend_.handshake()));
  // The first feedback (sequence 0) lets every controller loop start with a read.
  if (!peer.req_envelope) reply(peer, codec_.encodeFeedback(backend_.feedback()));
}

void DriveServer::handleCommand(const Incoming& m) {
  if (!isLeaseHolder(m.peer)) {
    return replyError(m.peer, {lease_size_ > 0 ? ErrorCode::kLeaseHeld : ErrorCode::kNotConnected,
                               lease_size_ > 0 ? leaseHeldText(std::chrono::steady_clock::now())
                                               : "send a Hello before drive commands"});
  }
  lease_seen_ = std::chrono::steady_clock::now();
  if (!backend_.validate(command_, error_)) {
    backend_.countRejected();
    observe(DriveEventKind::kRejected, &error_, m.body);
    replyError(m.peer, error_);
    endLeaseIfTripped();  // lockstep: rejected commands are what the watchdog counts
    return;
  }
  backend_.accept(command_);
  if (backend_.timingMode() != TimingMode::kLockstep) return;
  const DriveFeedbackFrame& fb = backend_.advance();
  if (!endLeaseIfRestarted(m.peer)) reply(m.peer, codec_.encodeFeedback(fb));
  if (observer_) observer_->onPeriod();  // after the reply: observers never delay the controller
  endLeaseIfTripped();
}

void DriveServer::publishFeedback() {
  if (lease_size_ == 0) {
    (void)backend_.takeRestart();
    return;
  }
  const Peer holder = leaseHolder();
  if (endLeaseIfRestarted(holder)) return;
  reply(holder, codec_.encodeFeedback(backend_.feedback()));
  endLeaseIfTripped();
  endLeaseIfGone();
}

// After a restart (the emulator's emulator.restart fault) the drive interface has
// forgotten the controller: it answers with NOT_CONNECTED instead of feedback, and only
// a new Hello is served.
bool DriveServer::endLeaseIfRestarted(const Peer& peer) {
  if (!backend_.takeRestart() || lease_size_ == 0) return false;
  observe(DriveEventKind::kRestart);
  post(EventKind::kRestart);
  replyError(peer, {ErrorCode::kNotConnected,
                    "the drive interface restarted (emulator.restart): drives off, send Hello"});
  dropLease();
  return true;
}

// A watchdog trip ends the lease once the controller has had the feedback that says so.
// The fault stays latched: the next controller's handshake reports it, and the drives
// stay off until a command with fault_reset.
void DriveServer::endLeaseIfTripped() {
  if (!backend_.takeWatchdogTrip() || lease_size_ == 0) return;
  observe(DriveEventKind::kWatchdog);
  post(EventKind::kWatchdog);
  dropLease();
}

}  // namespace hil::drive
