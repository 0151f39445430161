// The emulated drive network on its own: latency, hold-back, duplication, loss, order.
#include <gtest/gtest.h>

#include "hil/emu/drives/drive_network.h"

namespace hil::emu {
namespace {

DriveCommandFrame command(uint64_t sequence, bool reset = false) {
  DriveCommandFrame c;
  c.sequence = sequence;
  c.joint_count = 1;
  c.voltage[0] = static_cast<double>(sequence);
  c.fault_reset = reset;
  return c;
}

TEST(DriveNetwork, CommandsArriveInOrderLateHeldBackTwiceOrNever) {
  DriveNetwork ch;
  ch.send(command(1), 0, {});
  DriveNetwork::Delivery d = ch.deliver(0);
  ASSERT_NE(d.newest, nullptr);
  EXPECT_EQ(d.newest->sequence, 1u);
  ch.send(command(2), 1, {false, 2, false, false});  // two periods late
  EXPECT_EQ(ch.deliver(1).newest, nullptr);
  EXPECT_EQ(ch.deliver(2).newest, nullptr);
  ch.send(command(3), 3, {false, 0, true, false});  // held back behind the next
  ch.send(command(4), 3, {});
  d = ch.deliver(3);
  ASSERT_NE(d.newest, nullptr);
  EXPECT_EQ(d.newest->sequence, 4u) << "the late 2 came first, then 4; 3 behind it is stale";
  EXPECT_EQ(d.delivered, 2);
  EXPECT_EQ(ch.stale(), 1u);
  ch.send(command(5, true), 4, {false, 0, false, true});  // duplicated
  d = ch.deliver(4);
  EXPECT_EQ(d.delivered, 1);
  EXPECT_TRUE(d.fault_reset);
  EXPECT_EQ(ch.stale(), 2u) << "the copy carries a sequence the drives have";
  ch.send(command(6), 5, {true, 0, false, false});
  EXPECT_EQ(ch.deliver(5).newest, nullptr);
  EXPECT_EQ(ch.lost(), 1u);
  for (uint64_t k = 0; k < DriveNetwork::kDepth + 3; ++k) {
    ch.send(command(10 + k), 6, {false, 10, false, false});
  }
  EXPECT_EQ(ch.lost(), 4u) << "more in flight than the channel holds";
}

}  // namespace
}  // namespace hil::emu
