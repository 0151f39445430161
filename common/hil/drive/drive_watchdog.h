#pragma once
// The drives' communication watchdog: `limit` consecutive periods without a valid
// command while the drives are powered trip it. It latches (FaultLatch) and reacts:
// torque off at once, a quick stop (the drives' own speed loop brakes the motors over
// quick_stop_s, then torque off), or hold_last (the output of the moment it tripped is
// kept, not what arrives later). Only a fault reset, or a new session, ends the holding.
#include <cstdint>

#include "hil/drive/fault_latch.h"
#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::drive {

enum class WatchdogReaction {
  kTorqueOff,  // torque off and brakes on at once (the default; an STO)
  kQuickStop,  // brake the motors to standstill over quick_stop_s, then torque off
  kHoldLast,   // keep the last command's output (an EtherCAT "keep outputs" setting)
};

class DriveWatchdog {
 public:
  DriveWatchdog(uint32_t limit, WatchdogReaction reaction, double quick_stop_s)
      : limit_(limit),
        reaction_(reaction),
        quick_stop_ns_(static_cast<int64_t>(quick_stop_s * 1e9)) {}

  // A period without a valid command (or a rejected one in lockstep). The drives were
  // powered (`enabled`) following `following`; trips the latch at the limit.
  void missed(bool enabled, int64_t now_ns, const DriveCommandFrame& following, FaultLatch& latch) {
    ++missed_;
    if (!enabled || latch.watchdog() || missed_ < limit_) return;
    latch.tripWatchdog();
    trip_ns_ = now_ns;
    trip_pending_ = true;
    held_ = following;
    holding_ = reaction_ == WatchdogReaction::kHoldLast;
  }
  void fresh() { missed_ = 0; }
  // A new controller session: counting starts again, nothing held.
  void restart() { missed_ = 0, holding_ = false, trip_pending_ = false; }
  // A command with fault_reset arrived (the latch decides what it clears).
  void onFaultReset(const FaultLatch& latch) {
    if (latch.watchdog()) missed_ = 0;
    holding_ = false;
  }
  // True once after the period it tripped in: the channel ends the lease.
  bool takeTrip() {
    const bool t = trip_pending_;
    trip_pending_ = false;
    return t;
  }

  // What the drives follow: after a trip nothing new, until a fault reset.
  const DriveCommandFrame& following(const DriveCommandFrame& current, bool tripped) const {
    return tripped ? held_ : current;
  }
  bool quickStopping(bool tripped, int64_t now_ns) const {
    return tripped && reaction_ == WatchdogReaction::kQuickStop &&
           now_ns - trip_ns_ < quick_stop_ns_;
  }
  bool holding() const { return holding_; }
  uint32_t limit() const { return limit_; }
  // For a snapshot. A trip not yet taken is not state: the server takes it in the
  // same request as the period that tripped, before anything else is served.
  void visitState(StateArchive& a) { a(missed_), a(trip_ns_), a(held_), a(holding_); }

 private:
  uint32_t limit_;
  WatchdogReaction reaction_;
  int64_t quick_stop_ns_;
  uint32_t missed_ = 0;
  int64_t trip_ns_ = 0;
  bool trip_pending_ = false;
  DriveCommandFrame held_;
  bool holding_ = false;
};

}  // namespace hil::drive
