// A controller's Hello that arrives before the previous holder's Goodbye (which travels
// on another connection: ZeroMQ gives no order between them) is not refused for good: the
// client retries a LEASE_HELD within its handshake timeout, so the restart of a controller
// never meets a spurious refusal. A lease that stays held is still refused, naming the
// holder, once the timeout has passed. Over each drive transport.
#include <gtest/gtest.h>

#include <thread>

#include "await_output.h"
#include "daemon_fixture.h"
#include "raw_drive_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kData = HIL_TEST_DATA;

class LeaseHandover : public OverDriveTransports<> {
 protected:
  ChildProcess controller(const std::string& out) {
    return ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kData + "/short_move.yaml", "--name", "next"},
                               out);
  }
  DriveCommandFrame command(uint64_t sequence) {
    DriveCommandFrame c;
    c.sequence = sequence;
    c.joint_count = 5;
    return c;
  }
  const std::string out_ = scratchPath("handover.out");
};

TEST_P(LeaseHandover, AHelloThatOvertakesTheHoldersGoodbyeIsServedOnceTheGoodbyeArrives) {
  RawDrivePeer holder(ctx_, drive_);
  ASSERT_TRUE(holder.hello("previous")) << holder.refusal();
  ChildProcess next = controller(out_);
  // The next controller's Hello meets the lease held; the Goodbye comes 150 ms later.
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] {
    return s.status().errors[static_cast<size_t>(ErrorCode::kLeaseHeld)] > 0;
  })) << slurp(out_);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  holder.goodbye();
  EXPECT_EQ(next.wait(std::chrono::minutes(2)).value_or(-1), 0) << slurp(out_);
  EXPECT_EQ(slurp(out_).find("refused"), std::string::npos) << slurp(out_);
}

TEST_P(LeaseHandover, ALeaseThatStaysHeldIsRefusedNamingItsHolderAfterTheTimeout) {
  RawDrivePeer holder(ctx_, drive_);
  ASSERT_TRUE(holder.hello("still-running")) << holder.refusal();
  ChildProcess next = controller(out_);
  // The holder keeps commanding (its lease stays fresh) for longer than the timeout.
  DriveFeedbackFrame fb;
  WireError e;
  for (uint64_t k = 1; k <= 30; ++k) {
    ASSERT_EQ(holder.step(command(k), fb, e), EmulatorMessageKind::kFeedback) << e.message;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(next.wait(std::chrono::minutes(1)).value_or(-1), 1) << slurp(out_);
  EXPECT_NE(slurp(out_).find("lease-held"), std::string::npos) << slurp(out_);
  EXPECT_NE(slurp(out_).find("leased to controller 'still-running'"), std::string::npos)
      << slurp(out_);
  holder.goodbye();
}

INSTANTIATE_TEST_SUITE_P(Transports, LeaseHandover, ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
