// hil-bridge's realtime loop on the fake back end, with a controller peer over a real
// socket: it serves the drive protocol, and a SIGTERM puts the outputs in the safe
// state within one period (counted in the fake's periods, not on a wall clock).
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include "bridge_test_support.h"
#include "hil/bridge/bridge_loop.h"
#include "raw_drive_peer.h"
#include "scratch.h"

namespace hil::bridge::test {
namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop.store(true);
}

TEST(BridgeLoop, ASigtermPutsEnabledOutputsInTheSafeStateWithinOnePeriod) {
  BridgeConfig config = fakeConfig();
  config.control_period_ns = 4'000'000;  // slow enough for a test peer on a busy machine
  config.watchdog_periods = 250;
  FakeBackend io(config);
  BridgeOptions opt;
  opt.drive_endpoint = "ipc://" + hil::test::scratchPath("bridge-drive");
  opt.realtime_priority = false;
  g_stop = false;
  std::thread loop([&] { runBridge(config, io, opt, g_stop); });

  zmq::context_t ctx(1);
  hil::test::RawDrivePeer peer(ctx, opt.drive_endpoint);
  HandshakeInfo hs;
  ASSERT_TRUE(peer.hello("test-peer", &hs));
  EXPECT_EQ(hs.server_kind, ServerKind::kBridge);
  EXPECT_EQ(hs.drive_interface, "fake plant");
  EXPECT_EQ(hs.timing_mode, TimingMode::kRealtime);
  const int n = static_cast<int>(hs.joints.size());
  DriveFeedbackFrame f;
  WireError e;
  int enabled_periods = 0;
  for (uint64_t seq = 1; seq <= 400 && enabled_periods < 20; ++seq) {
    // One command per feedback frame: the bridge sends one every period.
    ASSERT_EQ(peer.step(command(seq, n, true, 0.5), f, e), EmulatorMessageKind::kFeedback)
        << e.message;
    if (f.status[0] & status_bit::kEnabled) ++enabled_periods;
  }
  ASSERT_EQ(enabled_periods, 20);

  const auto previous = std::signal(SIGTERM, onSignal);
  const uint64_t signalled_in = io.period();
  std::raise(SIGTERM);
  loop.join();
  std::signal(SIGTERM, previous);

  const auto t = io.trace();
  size_t from = 0;  // the first write at or after the signal's period
  while (from < t.size() && t[from].period < signalled_in) ++from;
  const long at = safeStateAt(t, from, n);
  ASSERT_GE(at, 0) << "no complete safe state after the signal";
  EXPECT_LE(t[static_cast<size_t>(at)].period - signalled_in, 1u)
      << "the safe state came " << t[static_cast<size_t>(at)].period - signalled_in
      << " periods after SIGTERM";
  for (size_t k = from; k < static_cast<size_t>(at); ++k) {
    EXPECT_NE(t[k].kind, FakeWrite::Kind::kBrake) << "nothing but voltages before it";
  }
}

}  // namespace
}  // namespace hil::bridge::test
