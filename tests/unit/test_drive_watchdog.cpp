// The drive's watchdog and its latched faults (DriveWatchdog, FaultLatch) on their own.
#include <gtest/gtest.h>

#include "hil/drive/drive_watchdog.h"
#include "hil/drive/fault_latch.h"

namespace hil::emu {
namespace {

using drive::DriveWatchdog;
using drive::FaultLatch;
using drive::WatchdogReaction;

// The watchdog looks at a command's sequence only.
DriveCommandFrame command(uint64_t sequence) {
  DriveCommandFrame c;
  c.sequence = sequence;
  return c;
}

TEST(FaultLatch, AResetClearsOnlyWhatNoLongerHasACause) {
  FaultLatch l;
  l.tripWatchdog();
  l.latchDriveFault(2);
  l.latchEstop();
  EXPECT_EQ(l.word(), fault_bit::kWatchdog | fault_bit::kDriveFault | fault_bit::kEstop);
  std::array<bool, kMaxJoints> active{};
  active[2] = true;
  l.reset(active, true);  // the drive fault and the e-stop are still there
  EXPECT_EQ(l.word(), fault_bit::kDriveFault | fault_bit::kEstop);
  l.reset({}, false);
  EXPECT_EQ(l.word(), 0u);
  l.latchEstop();
  l.powerUp();
  EXPECT_EQ(l.word(), 0u);
}

TEST(DriveWatchdog, TripsAtItsLimitOnlyWithTheDrivesOnAndHoldLastKeepsTheTripsOutput) {
  FaultLatch latch;
  DriveWatchdog w(3, WatchdogReaction::kHoldLast, 0.1);
  for (int k = 0; k < 10; ++k) w.missed(false, k, command(1), latch);
  EXPECT_FALSE(latch.watchdog()) << "drives off: nothing to watch";
  w.fresh();
  w.missed(true, 100, command(7), latch);
  w.missed(true, 101, command(7), latch);
  EXPECT_FALSE(latch.watchdog());
  w.missed(true, 102, command(7), latch);
  ASSERT_TRUE(latch.watchdog());
  EXPECT_TRUE(w.takeTrip());
  EXPECT_FALSE(w.takeTrip()) << "the trip is an event, once";
  EXPECT_TRUE(w.holding());
  EXPECT_EQ(w.following(command(8), true).sequence, 7u) << "not what arrives after the trip";
  w.restart();  // a new session: drives off, the latch stays
  EXPECT_FALSE(w.holding());
  EXPECT_TRUE(latch.watchdog());
  w.onFaultReset(latch);
  latch.reset({}, false);
  EXPECT_FALSE(latch.watchdog());
  EXPECT_EQ(w.following(command(9), latch.watchdog()).sequence, 9u);

  DriveWatchdog q(1, WatchdogReaction::kQuickStop, 0.1);
  FaultLatch l2;
  q.missed(true, 1'000'000'000, command(1), l2);
  EXPECT_TRUE(q.quickStopping(true, 1'050'000'000));
  EXPECT_FALSE(q.quickStopping(true, 1'100'000'000)) << "over after quick_stop_s";
}

}  // namespace
}  // namespace hil::emu
