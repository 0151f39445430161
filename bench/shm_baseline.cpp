#include "shm_baseline.h"

#include <stdexcept>
#include <vector>

#include "hil/sdk/shm_drive_link.h"

namespace hil::bench {

namespace {
constexpr std::chrono::milliseconds kTimeout{2000};

// The next feedback; with `sequence` > 0 it must be that command's.
void receiveReplyTo(sdk::ShmDriveLink& link, DriveFeedbackFrame& fb, uint64_t sequence) {
  WireError error;
  if (link.receive(fb, error, kTimeout) != sdk::ReceiveStatus::kFeedback) {
    throw std::runtime_error("minimal shm client: no feedback " + error.message);
  }
  if (sequence > 0 && fb.sequence != sequence) {
    throw std::runtime_error("minimal shm client: feedback of command " +
                             std::to_string(fb.sequence) + " after command " +
                             std::to_string(sequence) + " (not lockstep)");
  }
}
}  // namespace

LoopFigures minimalShmLoop(const std::string& drive, int n) {
  sdk::ShmDriveLink link(drive);
  const HandshakeInfo hs = link.connect("hil-bench minimal shm", kTimeout);
  DriveFeedbackFrame fb;
  receiveReplyTo(link, fb, 0);  // the frame that follows the handshake
  DriveCommandFrame cmd;
  cmd.joint_count = static_cast<int>(hs.joints.size());
  cmd.interface = hs.command_interface;
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  const auto t0 = Clock::now();
  for (int k = 1; k <= n; ++k) {
    cmd.sequence = static_cast<uint64_t>(k);
    cmd.controller_time_ns = int64_t{k} * hs.control_period_ns;
    const auto a = Clock::now();
    if (!link.send(cmd)) throw std::runtime_error("minimal shm client: the daemon is gone");
    receiveReplyTo(link, fb, cmd.sequence);
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  link.goodbye();
  return {n / total, percentiles(rtt)};
}

}  // namespace hil::bench
