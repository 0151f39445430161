// No stranger holds an shm:// slot (docs/PROTOCOL.md, "What closes a connection"): a
// connection gets its segment only with the handshake to an accepted Hello; one that sends
// a connect packet without a Hello, garbage, a truncated Hello, a Hello of another protocol
// or transport version, or a Hello refused LEASE_HELD is answered and closed at once; one
// that sends nothing is closed after a second, or sooner when a newer connection needs its
// slot. With 8 and more such peers of each kind against a real daemon, a controller
// connects and runs, its cycles consecutive; a burst of 24 non-blocking connects is taken
// (no EAGAIN) and each is answered in words. No wall-clock bounds: waits poll generously.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_connect.h"
#include "hil/drive/shm_segment.h"
#include "hil/wire/drive_codec.h"
#include "raw_shm_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

enum class Kind {
  kHeaderOnly,
  kGarbage,
  kTruncatedHello,
  kOldProtocol,
  kWrongTransport,
  kLeaseHeld
};
constexpr Kind kKinds[] = {Kind::kHeaderOnly,  Kind::kGarbage,        Kind::kTruncatedHello,
                           Kind::kOldProtocol, Kind::kWrongTransport, Kind::kLeaseHeld};

const char* nameOf(Kind k) {
  switch (k) {
    case Kind::kHeaderOnly:
      return "header only";
    case Kind::kGarbage:
      return "garbage";
    case Kind::kTruncatedHello:
      return "truncated Hello";
    case Kind::kOldProtocol:
      return "Hello of protocol 2";
    case Kind::kWrongTransport:
      return "transport version 2";
    case Kind::kLeaseHeld:
      break;
  }
  return "Hello while the lease is held";
}

// The connect packet a hostile peer of `kind` sends (its header and message).
std::vector<uint8_t> connectPacket(Kind kind) {
  DriveCodec codec;
  HelloInfo hello;
  hello.client_name = "stranger";
  if (kind == Kind::kOldProtocol) hello.protocol_version = 2;
  const auto h = codec.encodeHello(hello);
  std::vector<uint8_t> body(h.begin(), h.end());
  if (kind == Kind::kTruncatedHello) body.resize(body.size() / 2);
  if (kind == Kind::kGarbage) body.assign(40, 0xff);
  if (kind == Kind::kHeaderOnly) body.clear();
  const drive::ShmConnectHeader header{
      drive::kShmMagic,
      static_cast<uint16_t>(kind == Kind::kWrongTransport ? 2 : drive::kShmTransportVersion),
      drive::kShmAccepted};
  std::vector<uint8_t> out(sizeof header + body.size());
  std::memcpy(out.data(), &header, sizeof header);
  if (!body.empty()) std::memcpy(out.data() + sizeof header, body.data(), body.size());
  return out;
}

// What the server said to `kind` (an error code's name, or the refusal's text).
std::string expectedVerdict(Kind kind) {
  switch (kind) {
    case Kind::kHeaderOnly:
      return "a connect packet without a Hello";
    case Kind::kWrongTransport:
      return "shm drive transport version 3 here, the client's 2";
    case Kind::kGarbage:
    case Kind::kTruncatedHello:
      return "malformed";
    case Kind::kOldProtocol:
      return "protocol-version";
    case Kind::kLeaseHeld:
      break;
  }
  return "lease-held";
}

// The end of the connection from the server's side within `seconds` (what it sent before).
bool closedByServer(int fd, int seconds) {
  const int64_t deadline = drive::monotonicNs() + int64_t{seconds} * 1'000'000'000;
  while (drive::monotonicNs() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    uint8_t byte[256];
    const ssize_t n = ::recv(fd, byte, sizeof byte, MSG_DONTWAIT);
    if (n == 0) return true;
    if (n < 0 && errno != EAGAIN) return true;
  }
  return false;
}

// One hostile peer: connects, takes its greeting, sends its connect packet, and returns
// the server's verdict: the refusal's text, or the drive error's code; "segment" if it was
// given one (a failure), "open" if the server did not close it after its answer.
std::string hostile(const std::string& endpoint, Kind kind) {
  const drive::ShmEndpoint parsed = drive::parseShmEndpoint(endpoint);
  std::vector<uint8_t> rx(sizeof(drive::ShmConnectHeader) + drive::kShmMaxMessage);
  const int fd = drive::shmConnectSocket(parsed, endpoint);
  std::string verdict;
  try {
    long size = 0;
    (void)drive::shmAwaitServerPacket(fd, rx, size, std::chrono::seconds(10), false, endpoint);
    const std::vector<uint8_t> packet = connectPacket(kind);
    (void)::send(fd, packet.data(), packet.size(), MSG_NOSIGNAL);
    const int segment =
        drive::shmAwaitServerPacket(fd, rx, size, std::chrono::seconds(10), true, endpoint);
    if (segment >= 0) {
      ::close(segment);
      verdict = "segment";
    } else {
      DriveCodec codec;
      DriveFeedbackFrame fb;
      HandshakeInfo hs;
      WireError e;
      const auto kind_of = codec.decodeEmulatorMessage(
          rx.data() + sizeof(drive::ShmConnectHeader),
          static_cast<size_t>(size) - sizeof(drive::ShmConnectHeader), fb, hs, e);
      verdict = kind_of == EmulatorMessageKind::kError ? toString(e.code) : "not an error";
    }
  } catch (const std::exception& e) {
    verdict = e.what();  // a refusal by the transport, with its text
  }
  if (!closedByServer(fd, 5)) verdict += " (and left open)";
  ::close(fd);
  return verdict;
}

class ShmHostilePeers : public DaemonFixture {
 protected:
  bool shmDrive() const override { return true; }
  std::string dir() const {
    const std::string d = scratchPath("shm-hostile");
    std::filesystem::create_directories(d);
    return d;
  }

  // Eight silent peers take every slot.
  void takeEverySlot(std::vector<int>& silent) {
    const drive::ShmEndpoint parsed = drive::parseShmEndpoint(drive_);
    std::vector<uint8_t> rx(sizeof(drive::ShmConnectHeader) + drive::kShmMaxMessage);
    for (int i = 0; i < 8; ++i) {
      silent.push_back(drive::shmConnectSocket(parsed, drive_));
      long size = 0;
      ASSERT_NO_THROW(drive::shmAwaitServerPacket(silent.back(), rx, size, std::chrono::seconds(5),
                                                  false, drive_));
    }
  }

  // Ten peers of each kind at once, three rounds: each answered in its own words and
  // closed, unless every slot was taken at that moment (then refused for a newer one, or
  // as one too many, or reset while it was being refused); never given a segment, never
  // left open.
  void expectHostileRoundsAnswered() {
    std::mutex m;
    std::map<std::string, int> verdicts;
    std::map<Kind, int> expected;
    for (int round = 0; round < 3; ++round) {
      for (const Kind kind : kKinds) {
        std::vector<std::thread> peers;
        for (int p = 0; p < 10; ++p) {
          peers.emplace_back([&, kind] {
            const std::string v = hostile(drive_, kind);
            std::lock_guard<std::mutex> lock(m);
            ++verdicts[std::string(nameOf(kind)) + ": " + v];
            EXPECT_EQ(v.find("segment"), std::string::npos) << nameOf(kind) << ": " << v;
            EXPECT_EQ(v.find("left open"), std::string::npos) << nameOf(kind) << ": " << v;
            if (v.find(expectedVerdict(kind)) != std::string::npos) ++expected[kind];
          });
        }
        for (auto& t : peers) t.join();
      }
    }
    std::string table;
    for (const auto& [v, n] : verdicts) table += "  " + std::to_string(n) + " x " + v + "\n";
    for (const Kind kind : kKinds) {
      EXPECT_GE(expected[kind], 10) << nameOf(kind) << ": most get their own answer\n" << table;
    }
  }

  // A burst of 24 non-blocking connects: each taken (no EAGAIN) and answered.
  void expectBurstTaken() {
    const drive::ShmEndpoint parsed = drive::parseShmEndpoint(drive_);
    std::vector<int> burst;
    int eagain = 0;
    for (int i = 0; i < 24; ++i) {
      const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      socklen_t length = 0;
      const sockaddr_un addr = drive::shmSocketAddress(parsed.name, length);
      if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), length) != 0) {
        eagain += errno == EAGAIN ? 1 : 0;
        ::close(fd);
        continue;
      }
      burst.push_back(fd);
    }
    EXPECT_EQ(eagain, 0);
    EXPECT_EQ(burst.size(), 24u);
    for (const int fd : burst) {
      EXPECT_TRUE(closedByServer(fd, 10)) << "a silent peer of the burst kept its slot";
      ::close(fd);
    }
  }
};

TEST_F(ShmHostilePeers, StrangersOfEveryKindHoldNoSlotWhileAControllerConnectsAndRuns) {
  const std::string d = dir();
  // Eight silent peers take every slot before the controller comes.
  std::vector<int> silent;
  ASSERT_NO_FATAL_FAILURE(takeEverySlot(silent));
  const std::string program = d + "/hold.yaml", out = d + "/holder.out";
  std::ofstream(program) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                            "    - {type: dwell, duration_s: 100000}\n";
  ChildProcess holder =
      ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program", program}, out);
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return s.status().commands_applied >= 100; })) << slurp(out);
  for (const int fd : silent) {
    EXPECT_TRUE(closedByServer(fd, 5)) << "a silent peer kept its slot";
    ::close(fd);
  }
  expectHostileRoundsAnswered();
  expectBurstTaken();

  // The holder was never disturbed: still connected and running, nothing refused; it ends
  // only on its SIGINT (a lost lease or a stray message would have stopped it with exit 1).
  const DaemonStatus st = s.status();
  EXPECT_TRUE(st.controller_connected);
  EXPECT_EQ(st.commands_rejected, 0u);
  EXPECT_EQ(st.missed_periods, 0u);
  holder.signal(SIGINT);
  EXPECT_EQ(holder.wait(std::chrono::minutes(1)).value_or(-1), 130) << slurp(out);
  // And the next controller connects at once: no slot is left taken.
  const std::string next = d + "/next.out";
  EXPECT_EQ(ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                 kData + "/short_move.yaml"},
                                next)
                .wait(std::chrono::minutes(2))
                .value_or(-1),
            0)
      << slurp(next);
}

// A connection whose lease ended (its controller went silent for longer than the lease
// lasts, and another took it) is closed a second later: a holder that stops does not keep
// its slot either.
TEST_F(ShmHostilePeers, AConnectionThatLostItsLeaseIsClosedASecondLater) {
  RawShmPeer stalled(drive_);
  DriveCodec codec;
  HelloInfo hello;
  hello.client_name = "stalls";
  stalled.send(codec.encodeHello(hello));
  ASSERT_TRUE(stalled.receive().has_value()) << stalled.refusal();  // the handshake
  // Silent past the lease's second: the next controller takes the lease over.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const std::string next = dir() + "/takes-over.out";
  EXPECT_EQ(ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                 kData + "/short_move.yaml"},
                                next)
                .wait(std::chrono::minutes(2))
                .value_or(-1),
            0)
      << slurp(next);
  EXPECT_TRUE(stalled.closedByServer(std::chrono::milliseconds(5000)));
}

}  // namespace
}  // namespace hil::test
