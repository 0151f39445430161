#pragma once
// A drive-channel peer for tests: sends raw bytes or encoded frames, decodes replies.
// Over the endpoint's transport: ZeroMQ for ipc:// and tcp://, the co-located fast path
// for shm:// (RawShmPeer: there the first message sent is the connect packet).
#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <zmq.hpp>

#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"
#include "raw_shm_peer.h"

namespace hil::test {

class RawDrivePeer {
 public:
  RawDrivePeer(zmq::context_t& ctx, const std::string& endpoint) {
    if (drive::isShmEndpoint(endpoint)) {
      shm_ = std::make_unique<RawShmPeer>(endpoint);
      return;
    }
    socket_ = net::makeSocket(ctx, zmq::socket_type::dealer, net::driveLimits());
    socket_.connect(endpoint);
  }
  void send(std::span<const uint8_t> bytes) {
    if (shm_) return shm_->send(bytes);
    EXPECT_TRUE(net::sendOnChannel(socket_, Channel::kDrive, bytes, zmq::send_flags::none));
  }
  //! ZeroMQ only: `bytes` after `header` (empty: as one frame, without a header).
  void sendWithHeader(std::string_view header, std::span<const uint8_t> bytes) {
    if (!header.empty())
      socket_.send(zmq::buffer(header.data(), header.size()), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(bytes.data(), bytes.size()));
  }
  void sendRaw(const std::string& bytes) {
    send({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  }
  // The next message from the emulator, decoded; fails the test on a timeout.
  EmulatorMessageKind receive(DriveFeedbackFrame& f, WireError& e, HandshakeInfo& h) {
    if (shm_) {
      const auto bytes = shm_->receive();
      if (!bytes) {
        ADD_FAILURE() << "no reply within 3 s " << shm_->refusal();
        return EmulatorMessageKind::kInvalid;
      }
      return codec_.decodeEmulatorMessage(bytes->data(), bytes->size(), f, h, e);
    }
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(3000)) == 0) {
      ADD_FAILURE() << "no reply within 3 s";
      return EmulatorMessageKind::kInvalid;
    }
    zmq::message_t header, m;
    (void)net::receiveOnChannel(socket_, header, m);
    last_header_.assign(static_cast<const char*>(header.data()), header.size());
    return codec_.decodeEmulatorMessage(m.data(), m.size(), f, h, e);
  }
  //! ZeroMQ only: the header frame of the last reply (empty: it had none).
  const std::string& lastHeader() const { return last_header_; }
  ErrorCode expectError() {
    DriveFeedbackFrame f;
    WireError e;
    HandshakeInfo h;
    EXPECT_EQ(receive(f, e, h), EmulatorMessageKind::kError);
    return e.code;
  }
  // Hello, the handshake (into `handshake` if given) and the first feedback.
  bool hello(const std::string& name, HandshakeInfo* handshake = nullptr) {
    HelloInfo hello;
    hello.client_name = name;
    send(codec_.encodeHello(hello));
    DriveFeedbackFrame f;
    WireError e;
    HandshakeInfo h;
    const bool ok = receive(f, e, h) == EmulatorMessageKind::kHandshake;
    if (handshake) *handshake = h;
    return ok && receive(f, e, h) == EmulatorMessageKind::kFeedback;
  }
  void goodbye() { send(codec_.encodeGoodbye()); }
  // One lockstep period: the command out, its feedback (or error) back.
  EmulatorMessageKind step(const DriveCommandFrame& c, DriveFeedbackFrame& f, WireError& e) {
    HandshakeInfo h;
    send(codec_.encodeCommand(c));
    return receive(f, e, h);
  }
  //! shm:// only: why the server refused the connection (empty while it has not).
  std::string refusal() { return shm_ ? shm_->refusal() : std::string(); }
  //! Replies missed (shm:// only: a reader slower than the ring jumps to what is left).
  uint64_t skipped() const { return shm_ ? shm_->skipped() : 0; }
  DriveCodec codec_;

 private:
  zmq::socket_t socket_;
  std::unique_ptr<RawShmPeer> shm_;
  std::string last_header_;
};

}  // namespace hil::test
