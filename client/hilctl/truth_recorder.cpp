#include "hilctl/truth_recorder.h"

namespace hil::client {

void TruthRecorder::poll() {
  for (;;) {
    const v1::GroundTruthReply r = session_.groundTruth(true, next_, 0);  // a whole page
    for (const auto& s : r.samples()) {
      points_.push_back({s.step(), s.time_ns(),
                         Eigen::Vector3d(s.flange_position_m().x(), s.flange_position_m().y(),
                                         s.flange_position_m().z())});
    }
    const bool progressed = r.next_step() > next_;
    next_ = r.next_step();
    if (!r.more() || !progressed) return;
  }
}

}  // namespace hil::client
