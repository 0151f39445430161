// hil-bridge's cyclic path allocates nothing once warm: HardwareDrive's period on the fake
// back end (inputs, watchdog, outputs, feedback; the fake's write trace is a fixed ring),
// and the bridge loop's whole period (BridgeCycle: the drive server decoding a command
// and encoding its feedback, the drives, the session channel's check for a request, a
// fault latched by the e-stop posted and printed). operator new and malloc are counted.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "allocation_counter.h"
#include "bridge_test_support.h"
#include "hil/bridge/bridge_cycle.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_server.h"
#include "hil/session/session_channel.h"
#include "hil/wire/channel_header.h"
#include "hil/wire/drive_codec.h"

namespace hil::bridge::test {
namespace {

constexpr uint64_t kWarmUp = 50, kPeriods = 2000;

TEST(BridgeNoAllocation, TheCounterCountsAnAllocation) {
  startCounting();
  auto* p = new std::vector<int>(100);
  stopCounting();
  delete p;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(BridgeNoAllocation, HardwareDrivesPeriodOnTheFakeBackEndAllocatesNothing) {
  const BridgeConfig config = fakeConfig("fake.yaml");
  FakeBackend io(config);
  HardwareDrive drive(config, io);
  drive.beginSession();
  WireError e;
  uint64_t seq = 0;
  const auto period = [&](uint64_t k) {
    if (k % 7 != 0) {  // some periods without a command: the watchdog counts them
      const DriveCommandFrame c = command(++seq, 5, true, 0.5);
      ASSERT_TRUE(drive.validate(c, e)) << e.message;
      drive.accept(c);
    }
    drive.advance();
  };
  for (uint64_t k = 1; k <= kWarmUp; ++k) period(k);
  startCounting();
  for (uint64_t k = kWarmUp + 1; k <= kWarmUp + kPeriods; ++k) period(k);
  stopCounting();
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in " << kPeriods << " periods";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in " << kPeriods << " periods";
  EXPECT_TRUE(drive.enabled());
  EXPECT_EQ(drive.counters().periods, kWarmUp + kPeriods);
  EXPECT_GT(io.trace().size(), 0u);
}

// A controller's messages, encoded before the count: one per period, handed out when the
// test says a period's message has arrived; replies are counted, not kept.
class PrerecordedTransport : public drive::DriveTransport {
 public:
  explicit PrerecordedTransport(std::vector<std::vector<uint8_t>> messages)
      : messages_(std::move(messages)) {}
  void arrive() { ready_ = next_ < messages_.size(); }
  bool receive(drive::Incoming& m, bool) override {
    if (!ready_) return false;
    ready_ = false;
    const std::vector<uint8_t>& b = messages_[next_++];
    m.peer = {{&peer_, 1}, false};
    m.header = channelHeader(Channel::kDrive);
    m.body = {b.data(), b.size()};
    return true;
  }
  drive::SendStatus send(const drive::Peer&, std::span<const uint8_t> bytes) override {
    ++sent_;
    bytes_ += bytes.size();
    return drive::SendStatus::kSent;
  }
  uint64_t sent() const { return sent_; }

 private:
  std::vector<std::vector<uint8_t>> messages_;
  size_t next_ = 0;
  bool ready_ = false;
  uint8_t peer_ = 7;
  uint64_t sent_ = 0, bytes_ = 0;
};

std::vector<std::vector<uint8_t>> helloAndCommands(uint64_t count) {
  DriveCodec peer;
  HelloInfo hello;
  hello.client_name = "ctl";
  std::vector<std::vector<uint8_t>> out;
  const auto keep = [&](std::span<const uint8_t> b) { out.emplace_back(b.begin(), b.end()); };
  keep(peer.encodeHello(hello));
  for (uint64_t s = 1; s <= count; ++s) keep(peer.encodeCommand(command(s, 5, true, 0.5)));
  return out;
}

TEST(BridgeNoAllocation, TheBridgeLoopsPeriodWithServerSessionChannelAndEventLogAllocatesNothing) {
  const BridgeConfig config = fakeConfig("fake.yaml");
  FakeBackend io(config);
  HardwareDrive drive(config, io);
  PrerecordedTransport transport(helloAndCommands(kWarmUp + kPeriods));
  drive::DriveServer server(transport, drive, "bridge");
  drive::EventLog events(5, "hil-bridge");
  server.setEventLog(&events);
  zmq::context_t ctx(1);
  session::SessionChannel session(ctx, "inproc://bridge-no-allocation");  // no request comes
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  BridgeCycle cycle(server, drive, session, events, log);
  transport.arrive();  // the Hello
  ASSERT_EQ(server.drain(), 1u);
  ASSERT_TRUE(server.connected());
  const auto period = [&] {
    transport.arrive();
    cycle.period(0);  // the slack is over at once: the channel is only looked at
  };
  for (uint64_t k = 0; k < kWarmUp; ++k) period();
  // The counters see every thread: ZeroMQ's background threads (started with the
  // session channel's socket) must have run their own start-up mallocs first, which on a
  // loaded host they may do only later.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  startCounting();
  for (uint64_t k = 0; k < kPeriods; ++k) {
    if (k == kPeriods / 2) io.pressEstop(true);  // a fault latched: an event printed
    period();
  }
  stopCounting();
  EXPECT_EQ(g_allocations.load(), 0) << "operator new in " << kPeriods << " periods";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc in " << kPeriods << " periods";
  EXPECT_EQ(drive.counters().commands_applied, kWarmUp + kPeriods);
  EXPECT_NE(drive.faultWord() & fault_bit::kEstop, 0u);
  EXPECT_GE(transport.sent(), kWarmUp + kPeriods);  // the handshake and every feedback
  EXPECT_GT(std::ftell(log), 0) << "the fault's event was printed";
  std::fclose(log);
}

}  // namespace
}  // namespace hil::bridge::test
