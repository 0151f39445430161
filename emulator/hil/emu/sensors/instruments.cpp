#include "hil/emu/sensors/instruments.h"

#include <set>
#include <stdexcept>
#include <string>

#include "hil/util/config_error.h"

namespace hil::emu {

Instruments::Instruments(const std::vector<EncoderParams>& encoders,
                         const std::vector<SensorBuilder>& sensors,
                         const std::string& config_file) {
  for (const auto& e : encoders) encoders_.emplace_back(e);
  buildSensors(sensors, config_file);
}

// The scenario's sensors in their order; each says what its samples are and which
// sample faults act on them.
void Instruments::buildSensors(const std::vector<SensorBuilder>& sensors,
                               const std::string& config_file) {
  std::vector<int> trackers, accels;
  for (const SensorBuilder& build : sensors) {
    try {
      sensors_.push_back(build());
    } catch (const std::invalid_argument& e) {  // the sensor's own check of its parameters
      throw ConfigError(config_file, "sensors", e.what());
    }
    Sensor& s = *sensors_.back();
    const auto first = static_cast<int>(infos_.size());
    s.describe(infos_);
    for (int i = first; i < static_cast<int>(infos_.size()); ++i) {
      if (s.sampleFaults() == SampleFaults::kTracker) trackers.push_back(i);
      if (s.sampleFaults() == SampleFaults::kAccelerometer) accels.push_back(i);
    }
    if (s.mounted() != nullptr) {
      probe_ = s.mounted();
      probe_sample_ = first;
    }
  }
  if (infos_.size() > static_cast<size_t>(kMaxSensors)) {
    throw ConfigError(config_file, "sensors",
                      "more than " + std::to_string(kMaxSensors) + " sensor samples");
  }
  std::set<std::string> names;
  for (const SensorInfo& info : infos_) {
    if (!names.insert(info.name).second)
      throw ConfigError(config_file, "sensors", "two sensors named '" + info.name + "'");
  }
  sensor_faults_ = std::make_unique<SensorFaultStage>(trackers, accels);
}

// Encoders, the sensors in their order, the fault word, the sensor faults, the latency.
const DriveFeedbackFrame& Instruments::measure(const SensorContext& c, const DriveReport& drives,
                                               FaultInjector& faults) {
  feedback_.sequence = drives.sequence;
  feedback_.drive_time_ns = c.time_ns;
  feedback_.joint_count = static_cast<int>(encoders_.size());
  for (size_t k = 0; k < encoders_.size(); ++k) {
    feedback_.encoder_counts[k] = encoders_[k].counts(c.state.phi[k]);
    feedback_.status[k] = drives.status[k];
  }
  size_t at = 0;
  for (const auto& s : sensors_) {
    const auto n = static_cast<size_t>(s->samples());
    s->measure(c, std::span<SensorSample>(feedback_.sensors.data() + at, n));
    at += n;
  }
  feedback_.sensor_count = static_cast<int>(at);
  feedback_.fault_word = drives.fault_word;
  sensor_faults_->apply(faults.effects(), faults, feedback_);
  delivered_ = &delay_line_.push(feedback_, faults.effects().feedback_delay);
  return *delivered_;
}

bool Instruments::mountProbe(ProbeSetting s, const ArmPlant& plant, const PlantState& state,
                             Eigen::Vector3d& target, WireError& error) {
  if (probe_ == nullptr) {
    error = {ErrorCode::kInvalidArgument,
             "this scenario has no probe (add {kind: probe} to the emulator config's sensors)"};
    return false;
  }
  if (!probe_->check(s, plant.dof(), error)) return false;
  s.axis.normalize();
  target = plant.pointOnLink(state, s.link, s.point_in_link);
  probe_->mount(s, target);
  // The frame just measured shows it mounted (invalid until the next period reads it).
  feedback_.sensors[static_cast<size_t>(probe_sample_)] = probe_->reading(state.time_ns);
  return true;
}

void Instruments::unmountProbe() {
  if (probe_ != nullptr) probe_->unmount();
}

void Instruments::beginSession() {
  feedback_.sequence = 0;
  delay_line_.restart();
  delivered_ = &feedback_;
}

void Instruments::reset() {
  for (const auto& s : sensors_) s->reset();
  sensor_faults_->reset();
}

void Instruments::visitState(StateArchive& a) {
  sensor_faults_->visitState(a);
  delay_line_.visitState(a);
  for (const auto& s : sensors_) s->visitState(a);
}

void Instruments::visitDelivered(StateArchive& a) {
  bool measured_delivered = delivered_ == &feedback_;
  a(measured_delivered);
  if (a.isLoading() && a.ok())
    delivered_ = measured_delivered ? &feedback_ : &delay_line_.delivered();
}

}  // namespace hil::emu
