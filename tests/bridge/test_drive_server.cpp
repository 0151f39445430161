// The shared drive server over a transport that is not ZeroMQ (an in-process queue, as a
// shared-memory transport would be): lease, handshake, refusals and lockstep periods
// come from the server logic alone.
#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "bridge_test_support.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_server.h"
#include "hil/wire/channel_header.h"

namespace hil::bridge::test {
namespace {

class QueueTransport : public drive::DriveTransport {
 public:
  struct Sent {
    uint8_t peer;
    std::vector<uint8_t> bytes;
  };
  void push(uint8_t peer, std::span<const uint8_t> bytes) {
    in_.push_back({peer, {bytes.begin(), bytes.end()}});
  }
  bool receive(drive::Incoming& m, bool) override {
    if (in_.empty()) return false;
    current_ = in_.front();
    in_.pop_front();
    m.peer = {{&current_.peer, 1}, false};
    m.header = channelHeader(Channel::kDrive);
    m.body = {current_.bytes.data(), current_.bytes.size()};
    return true;
  }
  drive::SendStatus send(const drive::Peer& to, std::span<const uint8_t> bytes) override {
    if (to.id[0] == gone) return drive::SendStatus::kPeerGone;
    out.push_back({to.id[0], {bytes.begin(), bytes.end()}});
    return drive::SendStatus::kSent;
  }
  std::vector<Sent> out;
  uint8_t gone = 0;  // a peer whose connection has ended: replies to it fail

 private:
  std::deque<Sent> in_;
  Sent current_;
};

// A bridge's drive server on the fake back end, over the queue.
class DriveServerTest : public ::testing::Test {
 protected:
  const BridgeConfig config = fakeConfig("fake_lockstep.yaml");
  FakeBackend io{config};
  HardwareDrive drive{config, io};
  QueueTransport transport;
  drive::DriveServer server{transport, drive, "bridge"};
  DriveCodec peer;
  HelloInfo hello;
};

TEST_F(DriveServerTest, ServesLeaseHandshakeAndLockstepPeriodsOverAnyTransport) {
  hello.client_name = "a";
  transport.push(1, peer.encodeHello(hello));
  hello.client_name = "b";
  transport.push(2, peer.encodeHello(hello));
  transport.push(2, peer.encodeCommand(command(1, 5, true)));
  transport.push(1, peer.encodeCommand(command(1, 5, true, 1.0)));
  EXPECT_EQ(server.drain(), 4u);
  EXPECT_EQ(server.controllerName(), "a");

  DriveFeedbackFrame f;
  HandshakeInfo h;
  WireError e;
  ASSERT_EQ(transport.out.size(), 5u);  // a: handshake, feedback; b: two refusals; a: feedback
  auto decode = [&](size_t k) {
    const auto& b = transport.out[k].bytes;
    return peer.decodeEmulatorMessage(b.data(), b.size(), f, h, e);
  };
  EXPECT_EQ(decode(0), EmulatorMessageKind::kHandshake);
  EXPECT_EQ(h.server_kind, ServerKind::kBridge);
  EXPECT_EQ(decode(2), EmulatorMessageKind::kError);
  EXPECT_EQ(e.code, ErrorCode::kLeaseHeld);
  EXPECT_NE(e.message.find("leased to controller 'a'"), std::string::npos) << e.message;
  EXPECT_EQ(decode(3), EmulatorMessageKind::kError);
  EXPECT_EQ(transport.out[4].peer, 1);
  ASSERT_EQ(decode(4), EmulatorMessageKind::kFeedback);
  EXPECT_EQ(f.sequence, 1u) << "lockstep: the command ran one period";
  EXPECT_TRUE(f.status[0] & status_bit::kEnabled);

  transport.push(1, peer.encodeGoodbye());
  server.drain();
  EXPECT_FALSE(server.connected());
  EXPECT_FALSE(drive.enabled()) << "a Goodbye turns the drives off";
}

// A controller that vanishes (its process killed: no Goodbye; the transport finds it gone
// when the next reply goes out) loses its lease with the drives off, as at a Goodbye, and
// the next one is served at once.
TEST_F(DriveServerTest, ALeaseHolderFoundGoneEndsItsLeaseWithTheDrivesOff) {
  hello.client_name = "a";
  transport.push(1, peer.encodeHello(hello));
  transport.push(1, peer.encodeCommand(command(1, 5, true)));
  server.drain();
  ASSERT_TRUE(drive.enabled());
  transport.gone = 1;
  transport.push(1, peer.encodeCommand(command(2, 5, true)));
  server.drain();
  EXPECT_FALSE(server.connected());
  EXPECT_FALSE(drive.enabled()) << "the drives stayed on without a lease holder";
  hello.client_name = "b";
  transport.push(2, peer.encodeHello(hello));
  server.drain();
  EXPECT_EQ(server.controllerName(), "b");
}

}  // namespace
}  // namespace hil::bridge::test
