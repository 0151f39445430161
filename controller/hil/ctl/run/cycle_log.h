#pragma once
// Everything a run measured and commanded, one row per cycle, streamed as CSV
// (hil/log/controller_log_columns.h) while the run goes on: each row is formatted into a
// fixed buffer as it is added, and the buffer goes to the file once per emulated second
// (or when full), so a crash loses at most the last second. Rows are not kept: memory
// does not grow with the run (the first `keep_rows` are, for a test to look at). A write
// the disk refuses (ENOSPC, EIO, EFBIG) ends the log: the file is cut back to its last
// whole row, nothing more is written, and failed() says so for the cycle to stop on.
#include <sys/types.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/model/joint_vector.h"
#include "hil/wire/frames.h"
#include "hil_arm/errors.h"
#include "hil_arm/robot_state.h"

namespace hil::ctl {

//! The cycle's stop when the log could not be written (CycleLog::failure()).
class LogWriteFailed : public hil_arm::ControlException {
 public:
  explicit LogWriteFailed(const std::string& message)
      : hil_arm::ControlException(message, {.kind = hil_arm::StopKind::kOutputLost}) {}
};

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

// A size limit for the log: past `max_bytes` (0: none) it goes on in a new part, PATH.1,
// PATH.2, ..., each with the header (readable on its own); with `rotate` > 0 only the
// newest `rotate` parts are kept (the oldest removed as a new one opens).
struct LogLimits {
  uint64_t max_bytes = 0;
  uint32_t rotate = 0;
};

class CycleLog {
 public:
  // `law`: the law's signals (null: it has none), read at every add. `csv_path`
  // non-empty: the CSV is created now (header written; throws std::runtime_error naming
  // the file if it cannot be) and streamed.
  CycleLog(const HandshakeInfo& drive, size_t keep_rows, const LawSignals* law = nullptr,
           const std::string& csv_path = {}, const LogLimits& limits = {});
  ~CycleLog();  // what is buffered goes to the file
  CycleLog(const CycleLog&) = delete;
  CycleLog& operator=(const CycleLog&) = delete;
  //! One cycle: the state the law saw, its reference, and the command sent for it (the
  //! torque the drives take for it is state.tau_applied, after the send).
  void add(const hil_arm::RobotState& state, const ReferenceSample& ref,
           const hil_arm::Command& sent);
  size_t size() const { return added_; }  // rows added
  // Row k of the first keep_rows.
  const CycleRow& operator[](size_t k) const { return rows_[k]; }
  // Writes what is buffered and closes the file; throws std::runtime_error naming it if
  // any write failed (the cycle itself never throws for the log). Idempotent.
  void finish();
  const std::string& path() const { return path_; }
  //! A write failed: the log ended there (failure() says which file and why).
  bool failed() const { return write_errno_ != 0; }
  std::string failure() const;
  //! For tests: the write(2) the log uses (a disk that fills up).
  using WriteFn = ssize_t (*)(int fd, const void* data, size_t size);
  void setWriteFn(WriteFn write) { write_ = write; }

 private:
  void buildHeader();
  void writeHeader();
  void nextPart();
  void formatRow(const CycleRow& row);
  void flush();
  void fail(int error, size_t whole_bytes);

  const HandshakeInfo& drive_;
  const LawSignals* law_;
  int joints_;
  std::vector<CycleRow> rows_;  // the first keep_rows (room made at construction)
  CycleRow row_{};              // the row being added
  size_t added_ = 0, keep_rows_ = 0;
  std::string path_;
  int fd_ = -1;
  int write_errno_ = 0;  // the first failed write's errno, 0: none
  WriteFn write_;
  std::vector<char> buffer_;   // fixed size: formatted rows not yet written
  size_t used_ = 0;            // bytes of buffer_ in use
  size_t row_bytes_max_ = 0;   // the longest row formatting can give
  int64_t flushed_at_ns_ = 0;  // emulated time of the last flush
  std::string header_;
  LogLimits limits_;
  uint64_t part_ = 0, part_bytes_ = 0;  // the part being written (0: path_), its bytes
  std::array<char, 4096> part_path_{};  // formatted in place: a new part allocates nothing
  bool finished_ = false;
};

}  // namespace hil::ctl
