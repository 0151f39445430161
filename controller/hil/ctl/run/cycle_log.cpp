#include "hil/ctl/run/cycle_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "hil/log/controller_log_columns.h"

namespace hil::ctl {
namespace {

constexpr int64_t kFlushInterval_ns = 1'000'000'000;
constexpr size_t kFieldBytesMax = 32;  // ',' and an int64 or a double at 12 digits
constexpr size_t kRowsPerFlushMax = 20'000;

// write(2) until done; EINTR (a stop signal) is not an error. Returns 0 or the errno, and
// how many bytes went out.
int writeAll(CycleLog::WriteFn write, int fd, const char* data, size_t size, size_t& done) {
  done = 0;
  while (done < size) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    done += static_cast<size_t>(n);
  }
  return 0;
}

// Appends ",value" (no ',' when `first`); the same text as an ostream at precision 12.
template <typename T>
char* field(char* out, char* end, T value, bool first = false) {
  if (!first) *out++ = ',';
  if constexpr (std::is_floating_point_v<T>) {
    return std::to_chars(out, end, value, std::chars_format::general, 12).ptr;
  } else {
    return std::to_chars(out, end, value).ptr;
  }
}

}  // namespace

CycleLog::CycleLog(const HandshakeInfo& drive, size_t keep_rows, const LawSignals* law,
                   const std::string& csv_path, const LogLimits& limits)
    : drive_(drive),
      law_(law),
      joints_(static_cast<int>(drive.joints.size())),
      path_(csv_path),
      write_(::write),
      limits_(limits) {
  if (law_ != nullptr && law_->names.size() > static_cast<size_t>(kMaxLawSignals)) {
    throw std::invalid_argument("a law logs at most " + std::to_string(kMaxLawSignals) +
                                " signals");
  }
  if (law_ != nullptr && law_->units.size() != law_->names.size()) {
    throw std::invalid_argument("a law's signals need one unit each");
  }
  keep_rows_ = keep_rows;
  rows_.reserve(keep_rows);
  if (path_.empty()) return;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write log " + path_ + ": " + std::strerror(errno));
  size_t fields = 3 + 4 * static_cast<size_t>(joints_) + 3;
  for (const SensorInfo& s : drive_.sensors) fields += 2 + s.channels.size();
  fields += law_ == nullptr ? 0 : law_->names.size();
  row_bytes_max_ = fields * kFieldBytesMax + 1;
  const int64_t period_ns = std::max<int64_t>(1, drive_.control_period_ns);
  const auto rows_per_flush =
      std::min<size_t>(kRowsPerFlushMax, static_cast<size_t>(kFlushInterval_ns / period_ns) + 1);
  buffer_.resize(row_bytes_max_ * rows_per_flush);
  buildHeader();
  if (limits_.max_bytes > 0 && limits_.max_bytes < header_.size() + row_bytes_max_) {
    throw std::invalid_argument("log " + path_ + ": a part of at most " +
                                std::to_string(limits_.max_bytes) + " bytes holds no row (" +
                                std::to_string(header_.size() + row_bytes_max_) + " at least)");
  }
  if (path_.size() + 24 > part_path_.size()) throw std::invalid_argument("log path too long");
  writeHeader();
}

CycleLog::~CycleLog() {
  try {
    finish();
  } catch (...) {  // a destructor reports nothing; finish() on the normal way out does
  }
}

void CycleLog::buildHeader() {
  std::string& h = header_;
  const char* sep = "";
  for (const char* c : log::kCycleColumns) h.append(std::exchange(sep, ",")).append(c);
  const bool digital = drive_.command_interface == CommandInterface::kDigitalTorque;
  for (const log::JointQuantity& q : {log::kJointReference, log::kJointMeasured,
                                      log::commandQuantity(digital), log::kJointTorque}) {
    for (int i = 0; i < joints_; ++i) h.append(",").append(log::jointColumn(q, i));
  }
  for (const char* c : log::kCartesianColumns) h.append(",").append(c);
  for (const SensorInfo& s : drive_.sensors) {
    h.append(",").append(log::sensorColumn(s.name, "valid"));
    h.append(",").append(log::sensorColumn(s.name, "time_ns"));
    for (size_t k = 0; k < s.channels.size(); ++k) {
      const std::string unit = k < s.units.size() ? s.units[k] : "";
      h.append(",").append(log::sensorColumn(s.name, s.channels[k], unit));
    }
  }
  const size_t signals = law_ == nullptr ? 0 : law_->names.size();
  for (size_t k = 0; k < signals; ++k) {
    h.append(",").append(log::lawColumn(law_->names[k], law_->units[k]));
  }
  h.push_back('\n');
}

void CycleLog::writeHeader() {
  size_t done = 0;
  write_errno_ = writeAll(write_, fd_, header_.data(), header_.size(), done);
  part_bytes_ = header_.size();
  if (write_errno_ != 0) {
    throw std::runtime_error("cannot write log " + path_ + ": " + std::strerror(write_errno_));
  }
}

// The next part, PATH.N, with its header; the oldest beyond `rotate` removed. In the
// cycle: the names are formatted into a fixed buffer, a failure is kept for finish().
void CycleLog::nextPart() {
  flush();
  if (fd_ < 0) return;  // the flush failed: the log has ended
  if (::close(fd_) != 0 && write_errno_ == 0) write_errno_ = errno;
  fd_ = -1;
  if (write_errno_ != 0) return;
  ++part_;
  if (limits_.rotate > 0 && part_ >= limits_.rotate) {
    const uint64_t oldest = part_ - limits_.rotate;
    if (oldest == 0) {
      ::unlink(path_.c_str());
    } else {
      std::snprintf(part_path_.data(), part_path_.size(), "%s.%llu", path_.c_str(),
                    static_cast<unsigned long long>(oldest));
      ::unlink(part_path_.data());
    }
  }
  std::snprintf(part_path_.data(), part_path_.size(), "%s.%llu", path_.c_str(),
                static_cast<unsigned long long>(part_));
  fd_ = ::open(part_path_.data(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    if (write_errno_ == 0) write_errno_ = errno;
    return;
  }
  size_t done = 0;
  if (const int e = writeAll(write_, fd_, header_.data(), header_.size(), done); e != 0) {
    return fail(e, 0);
  }
  part_bytes_ = header_.size();
}

void CycleLog::add(const hil_arm::RobotState& st, const ReferenceSample& ref,
                   const hil_arm::Command& sent) {
  CycleRow& row = row_;
  row.time_ns = st.time_ns;
  row.sequence = sent.sequence;
  row.segment = ref.segment;
  for (int i = 0; i < joints_; ++i) {
    const auto u = static_cast<size_t>(i);
    row.q_ref[u] = ref.q(i);
    row.q_motor[u] = st.q(i);
    row.command[u] = sent.setpoint[u];
    row.torque[u] = st.tau_applied(i);
  }
  row.cartesian_ref = {ref.cartesian.x(), ref.cartesian.y(), ref.cartesian.z()};
  row.sensors = st.sensors;
  if (law_ != nullptr) row.law = law_->values;
  ++added_;
  if (rows_.size() < keep_rows_) rows_.push_back(row);
  if (fd_ < 0) return;
  if (limits_.max_bytes > 0 && part_bytes_ + used_ + row_bytes_max_ > limits_.max_bytes) {
    nextPart();
    if (fd_ < 0) return;
  }
  if (buffer_.size() - used_ < row_bytes_max_) flush();
  formatRow(row);
  if (row.time_ns - flushed_at_ns_ >= kFlushInterval_ns) {
    flush();
    flushed_at_ns_ = row.time_ns;
  }
}

void CycleLog::formatRow(const CycleRow& r) {
  char* out = buffer_.data() + used_;
  char* const end = buffer_.data() + buffer_.size();
  out = field(out, end, r.time_ns, true);
  out = field(out, end, r.sequence);
  out = field(out, end, r.segment);
  for (const auto* a : {&r.q_ref, &r.q_motor, &r.command, &r.torque}) {
    for (int i = 0; i < joints_; ++i) out = field(out, end, (*a)[static_cast<size_t>(i)]);
  }
  for (const double c : r.cartesian_ref) out = field(out, end, c);
  for (size_t k = 0; k < drive_.sensors.size(); ++k) {
    const SensorSample& s = r.sensors[k];
    out = field(out, end, s.valid ? 1 : 0);
    out = field(out, end, s.sample_time_ns);
    for (size_t v = 0; v < drive_.sensors[k].channels.size(); ++v) {
      out = field(out, end, s.values[v]);
    }
  }
  const size_t signals = law_ == nullptr ? 0 : law_->names.size();
  for (size_t k = 0; k < signals; ++k) out = field(out, end, r.law[k]);
  *out++ = '\n';
  used_ = static_cast<size_t>(out - buffer_.data());
}

void CycleLog::flush() {
  if (fd_ < 0 || used_ == 0) return;
  size_t done = 0;
  const int e = writeAll(write_, fd_, buffer_.data(), used_, done);
  if (e != 0) {
    // The rows that went out whole stay; a partial last one is cut off.
    const auto* last = static_cast<const char*>(::memrchr(buffer_.data(), '\n', done));
    return fail(e, last == nullptr ? 0 : static_cast<size_t>(last - buffer_.data()) + 1);
  }
  part_bytes_ += used_;
  used_ = 0;
}

// The log ends: the part is cut back to `whole_bytes` past what earlier flushes wrote, and
// closed; nothing more is written.
void CycleLog::fail(int error, size_t whole_bytes) {
  if (write_errno_ == 0) write_errno_ = error;
  (void)::ftruncate(fd_, static_cast<off_t>(part_bytes_ + whole_bytes));
  (void)::close(fd_);
  fd_ = -1;
  used_ = 0;
}

std::string CycleLog::failure() const {
  if (write_errno_ == 0) return {};
  const std::string part = part_ == 0 ? path_ : path_ + "." + std::to_string(part_);
  return "cannot write log " + part + ": " + std::strerror(write_errno_) +
         " (the log ends at its last whole row)";
}

void CycleLog::finish() {
  if (path_.empty() || finished_) return;
  finished_ = true;
  flush();
  if (fd_ >= 0 && ::close(fd_) != 0 && write_errno_ == 0) write_errno_ = errno;
  fd_ = -1;
  if (write_errno_ != 0) throw std::runtime_error(failure());
}

}  // namespace hil::ctl
