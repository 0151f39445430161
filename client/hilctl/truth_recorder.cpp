#include "hilctl/truth_recorder.h"

#include <stdexcept>

namespace hil::client {

TruthRecorder::TruthRecorder(session::SessionClient& session, const std::string& csv_path,
                             uint64_t from_step)
    : session_(session), next_(from_step), csv_path_(csv_path), csv_(csv_path) {
  csv_ << "step,time_ns,flange_x_m,flange_y_m,flange_z_m\n";
  csv_.precision(12);
  if (!csv_) throw std::runtime_error("cannot write " + csv_path_);
}

void TruthRecorder::write(const TruthPoint& p) {
  csv_ << p.step << ',' << p.time_ns << ',' << p.flange.x() << ',' << p.flange.y() << ','
       << p.flange.z() << '\n';
}

void TruthRecorder::poll() {
  for (;;) {
    const TruthPage r = session_.groundTruth(true, next_, 0);  // a whole page
    for (const TruthState& s : r.samples) {
      points_.push_back({s.step, s.time_ns, s.flange_position_m});
      write(points_.back());
    }
    const bool progressed = r.next_step > next_;
    next_ = r.next_step;
    if (!r.more || !progressed) break;
  }
  csv_.flush();
  if (!csv_) throw std::runtime_error("cannot write " + csv_path_ + " (disk full?)");
}

}  // namespace hil::client
