#include "hil/emu/drives/drive_network.h"

namespace hil::emu {

void DriveNetwork::send(const DriveCommandFrame& c, uint64_t step, const CommandFate& fate) {
  if (fate.lost) {
    ++lost_;
    return;
  }
  const uint64_t due =
      2 * (step + static_cast<uint64_t>(fate.delay_periods)) + (fate.held_back ? 1u : 0u);
  for (int copies = fate.duplicated ? 2 : 1; copies > 0; --copies) {
    InFlight* slot = nullptr;
    for (auto& f : in_flight_) {
      if (!f.used) {
        slot = &f;
        break;
      }
    }
    if (slot == nullptr) {  // more in flight than the channel holds: this one is lost
      ++lost_;
      return;
    }
    *slot = {true, due, arrivals_++, c};
  }
}

DriveNetwork::Delivery DriveNetwork::deliver(uint64_t step) {
  const uint64_t now = 2 * step + 1;
  Delivery d;
  for (;;) {
    InFlight* next = nullptr;
    for (auto& f : in_flight_) {
      if (f.used && f.due <= now &&
          (next == nullptr || f.due < next->due || (f.due == next->due && f.order < next->order))) {
        next = &f;
      }
    }
    if (next == nullptr) return d;
    next->used = false;
    if (next->command.sequence <= last_delivered_sequence_) {
      ++stale_;
      continue;
    }
    last_delivered_sequence_ = next->command.sequence;
    delivered_ = next->command;
    d.newest = &delivered_;
    ++d.delivered;
    d.fault_reset = d.fault_reset || delivered_.fault_reset;
  }
}

void DriveNetwork::clear() {
  for (auto& f : in_flight_) f.used = false;
  last_delivered_sequence_ = 0;
}

}  // namespace hil::emu
