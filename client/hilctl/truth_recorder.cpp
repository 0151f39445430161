#include "hilctl/truth_recorder.h"

namespace hil::client {

void TruthRecorder::poll() {
  for (;;) {
    const TruthPage r = session_.groundTruth(true, next_, 0);  // a whole page
    for (const TruthState& s : r.samples)
      points_.push_back({s.step, s.time_ns, s.flange_position_m});
    const bool progressed = r.next_step > next_;
    next_ = r.next_step;
    if (!r.more || !progressed) return;
  }
}

}  // namespace hil::client
