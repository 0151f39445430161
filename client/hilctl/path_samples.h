#pragma once
// A segment of a run as the evaluation needs it: each of the controller log's cycles in
// the segment with its reference and the ground truth of the same period (the
// emulator's flange at the feedback's time).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hilctl/controller_log.h"
#include "hilctl/truth_recorder.h"

namespace hil::client {

struct PathSample {
  int64_t time_ns;
  size_t row;             // in the controller log
  Eigen::Vector3d ref;    // the interpolator's Cartesian reference, m
  Eigen::Vector3d truth;  // the flange, m
};

// Throws naming the log if a cycle has no ground truth or the segment no cycle.
std::vector<PathSample> pathSamples(const ControllerLog& log, const std::vector<TruthPoint>& truth,
                                    int segment);

}  // namespace hil::client
