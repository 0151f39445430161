#include "hil/ctl/run/cycle_log.h"

#include <fstream>
#include <stdexcept>
#include <utility>

#include "hil/log/controller_log_columns.h"

namespace hil::ctl {

CycleLog::CycleLog(const HandshakeInfo& drive, size_t capacity, const LawSignals* law)
    : drive_(drive), law_(law), joints_(static_cast<int>(drive.joints.size())) {
  if (law_ != nullptr && law_->names.size() > static_cast<size_t>(kMaxLawSignals)) {
    throw std::invalid_argument("a law logs at most " + std::to_string(kMaxLawSignals) +
                                " signals");
  }
  rows_.reserve(capacity);
}

void CycleLog::add(const DriveFeedbackFrame& fb, const ReferenceSample& ref,
                   const JointVector& q_motor, const DriveCommandFrame& cmd,
                   const JointVector& torque) {
  CycleRow& row = rows_.emplace_back();
  row.time_ns = fb.emulator_time_ns;
  row.sequence = cmd.sequence;
  row.segment = ref.segment;
  for (int i = 0; i < joints_; ++i) {
    const auto u = static_cast<size_t>(i);
    row.q_ref[u] = ref.q(i);
    row.q_motor[u] = q_motor(i);
    row.command[u] = cmd.setpoint(u);
    row.torque[u] = torque(i);
  }
  row.cartesian_ref = {ref.cartesian.x(), ref.cartesian.y(), ref.cartesian.z()};
  row.sensors = fb.sensors;
  if (law_ != nullptr) row.law = law_->values;
}

void CycleLog::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write log " + path);
  const char* sep = "";
  for (const char* c : log::kCycleColumns) out << std::exchange(sep, ",") << c;
  const bool digital = drive_.command_interface == CommandInterface::kDigitalTorque;
  for (const char* q : {log::kJointReferenceAndMeasured[0], log::kJointReferenceAndMeasured[1],
                        log::commandQuantity(digital), log::kJointTorque}) {
    for (int i = 0; i < joints_; ++i) out << ',' << log::jointColumn(q, i);
  }
  for (const char* c : log::kCartesianColumns) out << ',' << c;
  for (const SensorInfo& s : drive_.sensors) {
    out << ',' << log::sensorColumn(s.name, "valid") << ',' << log::sensorColumn(s.name, "time_ns");
    for (const std::string& ch : s.channels) out << ',' << log::sensorColumn(s.name, ch);
  }
  const size_t signals = law_ == nullptr ? 0 : law_->names.size();
  for (size_t k = 0; k < signals; ++k) out << ',' << log::lawColumn(law_->names[k]);
  out << '\n';
  out.precision(12);
  for (const CycleRow& r : rows_) {
    out << r.time_ns << ',' << r.sequence << ',' << r.segment;
    for (const auto* a : {&r.q_ref, &r.q_motor, &r.command, &r.torque}) {
      for (int i = 0; i < joints_; ++i) out << ',' << (*a)[static_cast<size_t>(i)];
    }
    out << ',' << r.cartesian_ref[0] << ',' << r.cartesian_ref[1] << ',' << r.cartesian_ref[2];
    for (size_t k = 0; k < drive_.sensors.size(); ++k) {
      const SensorSample& s = r.sensors[k];
      out << ',' << (s.valid ? 1 : 0) << ',' << s.sample_time_ns;
      for (size_t v = 0; v < drive_.sensors[k].channels.size(); ++v) out << ',' << s.values[v];
    }
    for (size_t k = 0; k < signals; ++k) out << ',' << r.law[k];
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write log " + path);
}

}  // namespace hil::ctl
