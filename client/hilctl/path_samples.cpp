#include "hilctl/path_samples.h"

#include <stdexcept>
#include <string>

namespace hil::client {

std::vector<PathSample> pathSamples(const ControllerLog& log, const std::vector<TruthPoint>& truth,
                                    int segment) {
  std::vector<PathSample> out;
  size_t t = 0;
  for (size_t i = 0; i < log.time_ns.size(); ++i) {
    if (log.segment[i] != segment) continue;
    const int64_t now = log.time_ns[i];
    while (t < truth.size() && truth[t].time_ns < now) ++t;
    if (t == truth.size() || truth[t].time_ns != now) {
      throw std::runtime_error(log.file + ": no ground truth at " + std::to_string(now) + " ns");
    }
    out.push_back({now, i, log.cartesian_ref[i], truth[t].flange});
  }
  if (out.empty()) {
    throw std::runtime_error(log.file + ": no cycle in segment " + std::to_string(segment + 1));
  }
  return out;
}

}  // namespace hil::client
