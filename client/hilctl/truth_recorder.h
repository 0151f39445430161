#pragma once
// Pages the daemon's ground-truth history out while a run goes on, so that a run of
// any length is evaluated without loss; a gap (history overwritten before it was read)
// is an error, not a silently shorter record.
#include <Eigen/Core>
#include <vector>

#include "hil/net/session_client.h"

namespace hil::client {

struct TruthPoint {
  uint64_t step;
  int64_t time_ns;
  Eigen::Vector3d flange;
};

class TruthRecorder {
 public:
  explicit TruthRecorder(net::SessionClient& session, uint64_t from_step = 0)
      : session_(session), next_(from_step) {}
  // Fetches everything stored since the last call. Throws SessionRefused(kHistoryLost)
  // if samples were overwritten before they were read.
  void poll();
  const std::vector<TruthPoint>& points() const { return points_; }

 private:
  net::SessionClient& session_;
  uint64_t next_;
  std::vector<TruthPoint> points_;
};

}  // namespace hil::client
