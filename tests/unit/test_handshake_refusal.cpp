// A client without CURVE keys against a server that requires CURVE is told so, also when
// its first message is sent after the handshake has failed. When the client reads the
// server's greeting before the server hangs up, libzmq ends the connection for good (a
// protocol error is not retried) and the socket has no pipe: a send cannot even be queued.
// The controller's drive client and the session client then wait for room within their
// timeout and explain the timeout, instead of failing at once with "does not accept
// messages" (which a loaded CI machine showed). The server here is a bare TCP peer that
// sends a CURVE server's ZMTP 3.0 greeting and stays connected, so that the client, not
// the server, sees the mismatch every time.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <thread>
#include <zmq.hpp>

#include "hil/sdk/zmq_drive_link.h"
#include "hil/session/session_client.h"

namespace hil::net {
namespace {

class HandshakeRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(listener_, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ASSERT_EQ(::bind(listener_, reinterpret_cast<sockaddr*>(&a), len), 0);
    ASSERT_EQ(::listen(listener_, 4), 0);
    ASSERT_EQ(::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len), 0);
    endpoint_ = "tcp://127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    server_ = std::thread([this] { serveGreetings(); });
  }
  void TearDown() override {
    ::shutdown(listener_, SHUT_RDWR);  // ends accept()
    server_.join();
    for (int fd : peers_) ::close(fd);
    ::close(listener_);
  }
  // signature, version 3.0, mechanism "CURVE", as-server 1, filler
  void serveGreetings() {
    std::array<uint8_t, 64> greeting{};
    greeting[0] = 0xff;
    greeting[9] = 0x7f;
    greeting[10] = 3;
    const char mechanism[] = "CURVE";
    std::copy(mechanism, mechanism + 5, greeting.begin() + 12);
    greeting[32] = 1;
    for (;;) {
      const int fd = ::accept(listener_, nullptr, nullptr);
      if (fd < 0) return;
      peers_.push_back(fd);  // kept open: the client must find the mismatch itself
      (void)!::send(fd, greeting.data(), greeting.size(), MSG_NOSIGNAL);
    }
  }
  // Long enough for the greeting to fail on an idle machine; on a loaded one the message
  // is queued before the failure instead, the other way the clients must explain.
  static void letTheHandshakeFail() { std::this_thread::sleep_for(std::chrono::milliseconds(500)); }

  int listener_ = -1;
  std::vector<int> peers_;
  std::thread server_;
  std::string endpoint_;
  zmq::context_t ctx_{1};
};

// The second attempt on the same client is sure to find no pipe: the first one's wait
// has let the socket take in the end of its connection.
TEST_F(HandshakeRefusal, TheDriveClientSaysCurveIsRequiredAtEveryAttempt) {
  sdk::ZmqDriveLink client(ctx_, endpoint_);
  letTheHandshakeFail();
  for (int attempt = 1; attempt <= 2; ++attempt) {
    try {
      (void)client.connect("test", std::chrono::milliseconds(300));
      FAIL() << "a handshake from a CURVE server without keys";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("requires CURVE"), std::string::npos)
          << "attempt " << attempt << ": " << e.what();
    }
  }
}

TEST_F(HandshakeRefusal, TheSessionClientSaysCurveIsRequired) {
  session::SessionClient client(ctx_, endpoint_, std::chrono::milliseconds(300));
  letTheHandshakeFail();
  try {
    (void)client.status();
    FAIL() << "a reply from a CURVE server without keys";
  } catch (const session::SessionTimeout& e) {
    EXPECT_NE(std::string(e.what()).find("requires CURVE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::net
