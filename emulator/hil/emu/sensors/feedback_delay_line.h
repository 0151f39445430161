#pragma once
// Sensor latency on the feedback path: the frame of `delay` periods ago, never older than
// the one sent before (a late frame does not overtake an earlier one). Fixed-size.
#include <algorithm>
#include <array>
#include <cstdint>

#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::emu {

class FeedbackDelayLine {
 public:
  static constexpr int kDepth = 64;
  // Nothing of an earlier session is sent: latency builds up again from here.
  void restart() { count_ = 0, delivered_index_ = 0; }
  // Takes the frame just measured; returns the one to send, `delay` periods old at most.
  // The frame the last push() returned when that was not the measured one.
  const DriveFeedbackFrame& delivered() const { return frames_[delivered_index_ % kDepth]; }
  // The frames from the last one sent on: no later push returns an older one.
  void visitState(StateArchive& a) {
    a(count_), a(delivered_index_);
    a.ring(frames_, delivered_index_, count_ - delivered_index_);
  }
  const DriveFeedbackFrame& push(const DriveFeedbackFrame& measured, int delay) {
    frames_[count_ % kDepth] = measured;
    ++count_;
    const uint64_t newest = count_ - 1;
    const uint64_t d = std::min<uint64_t>(static_cast<uint64_t>(std::max(delay, 0)),
                                          std::min<uint64_t>(newest, kDepth - 1));
    delivered_index_ = std::max(delivered_index_, newest - d);
    return d == 0 && delivered_index_ == newest ? measured : frames_[delivered_index_ % kDepth];
  }

 private:
  std::array<DriveFeedbackFrame, kDepth> frames_{};
  uint64_t count_ = 0;
  uint64_t delivered_index_ = 0;
};

}  // namespace hil::emu
