#pragma once
// Everything a run measured and commanded, one row per cycle, kept in memory (room for
// every planned cycle is made before the drives enable, so the cycle does not allocate)
// and written as CSV (hil/log/controller_log_columns.h) at the end, also after a stop.
#include <array>
#include <string>
#include <vector>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/model/joint_vector.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/wire/frames.h"

namespace hil::ctl {

struct CycleRow {
  int64_t time_ns;
  uint64_t sequence;
  int segment;
  std::array<double, kMaxJoints> q_ref, q_motor, torque;
  std::array<double, kMaxJoints> command;  // in the drives' unit: V or per mille
  std::array<double, 3> cartesian_ref;
  std::array<SensorSample, kMaxSensors> sensors;  // as the drive interface delivered them
  std::array<double, kMaxLawSignals> law;         // the law's own signals
};

class CycleLog {
 public:
  // `law`: the law's signals (null: it has none), read at every add.
  CycleLog(const HandshakeInfo& drive, size_t capacity, const LawSignals* law = nullptr);
  void add(const DriveFeedbackFrame& fb, const ReferenceSample& ref, const JointVector& q_motor,
           const DriveCommandFrame& cmd, const JointVector& torque);
  size_t size() const { return rows_.size(); }
  const CycleRow& operator[](size_t k) const { return rows_[k]; }
  // Throws std::runtime_error if the file cannot be written.
  void write(const std::string& path) const;

 private:
  const HandshakeInfo& drive_;
  const LawSignals* law_;
  int joints_;
  std::vector<CycleRow> rows_;
};

}  // namespace hil::ctl
