#pragma once
// The emulated drive network between the controller and the drives (its fault model,
// not a socket): a command taken in for a period reaches the drives then, later
// (latency, jitter, a held-back command), twice (duplication) or never (loss), as the
// network's faults decide. The drives take the due commands in order and ignore one
// older than the newest they have (a reordered or duplicated copy), as a drive ignores a
// repeated sequence number. Fixed-size.
#include <array>
#include <cstdint>

#include "hil/emu/faults/fault_injector.h"
#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::emu {

class DriveNetwork {
 public:
  static constexpr int kDepth = 64;  // commands in flight at most

  // A command arrived for the period of step `step`; `fate` is what the channel does to it.
  void send(const DriveCommandFrame& command, uint64_t step, const CommandFate& fate);
  struct Delivery {
    const DriveCommandFrame* newest = nullptr;  // the command the drives follow from now on
    int delivered = 0;                          // fresh commands taken in this period
    bool fault_reset = false;                   // one of them carried the fault-reset bit
  };
  // The commands due in the period of step `step`.
  Delivery deliver(uint64_t step);
  void clear();

  uint64_t lost() const { return lost_; }
  uint64_t stale() const { return stale_; }
  void visitState(StateArchive& a) {
    for (InFlight& f : in_flight_) {  // a free slot's contents are written before use
      a(f.used);
      if (f.used || a.isBounding()) a(f.due), a(f.order), a(f.command);
    }
    a(arrivals_), a(last_delivered_sequence_), a(delivered_), a(lost_), a(stale_);
  }

 private:
  struct InFlight {
    bool used = false;
    uint64_t due = 0;    // 2 x the period's step (+1: held back behind that period's own)
    uint64_t order = 0;  // arrival order among equal `due`
    DriveCommandFrame command;
  };
  std::array<InFlight, kDepth> in_flight_{};
  uint64_t arrivals_ = 0;
  uint64_t last_delivered_sequence_ = 0;
  DriveCommandFrame delivered_;
  uint64_t lost_ = 0, stale_ = 0;
};

}  // namespace hil::emu
