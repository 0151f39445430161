#include "hilctl/truth_recorder.h"

namespace hil::client {

void TruthRecorder::poll() {
  for (;;) {
    const v1::GroundTruthReply r = session_.groundTruth(true, next_, 20000);
    for (const auto& s : r.samples()) {
      points_.push_back({s.step(), s.time_ns(),
                         Eigen::Vector3d(s.flange_position_m().x(), s.flange_position_m().y(),
                                         s.flange_position_m().z())});
    }
    const bool more = r.next_step() > next_ && r.samples_size() == 20000;
    next_ = r.next_step();
    if (!more) return;
  }
}

}  // namespace hil::client
