#pragma once
// Pages the daemon's ground-truth history out while a run goes on, so that a run of
// any length is evaluated without loss; a gap (history overwritten before it was read)
// is an error, not a silently shorter record. Each page goes to the CSV as it arrives
// (flushed per poll: a run stopped half-way leaves what was read on disk); the points
// stay in memory for the experiment's analysis (40 B per period).
#include <Eigen/Core>
#include <fstream>
#include <string>
#include <vector>

#include "hil/session/session_client.h"

namespace hil::client {

struct TruthPoint {
  uint64_t step;
  int64_t time_ns;
  Eigen::Vector3d flange;
};

class TruthRecorder {
 public:
  //! Writes the CSV's header to `csv_path` (throws naming it if it cannot).
  TruthRecorder(session::SessionClient& session, const std::string& csv_path,
                uint64_t from_step = 0);
  // Fetches everything stored since the last call and appends it to the CSV. Throws
  // SessionRefused(kHistoryLost) if samples were overwritten before they were read, and
  // std::runtime_error naming the CSV if a write failed.
  void poll();
  const std::vector<TruthPoint>& points() const { return points_; }

 private:
  void write(const TruthPoint& p);

  session::SessionClient& session_;
  uint64_t next_;
  std::string csv_path_;
  std::ofstream csv_;
  std::vector<TruthPoint> points_;
};

}  // namespace hil::client
