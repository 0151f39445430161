#include "hil/wire/drive_convert.h"

#include <string>

namespace hil {

void toProto(const DriveCommandFrame& c, v3::DriveCommand* cmd) {
  cmd->set_sequence(c.sequence);
  cmd->set_controller_time_ns(c.controller_time_ns);
  cmd->set_enable(c.enable);
  cmd->set_fault_reset(c.fault_reset);
  if (c.interface == CommandInterface::kDigitalTorque) {
    cmd->mutable_torque_permille()->Reserve(c.joint_count);
    for (int i = 0; i < c.joint_count; ++i) {
      cmd->add_torque_permille(c.torque_permille[static_cast<size_t>(i)]);
    }
    return;
  }
  cmd->mutable_voltage()->Reserve(c.joint_count);
  for (int i = 0; i < c.joint_count; ++i) cmd->add_voltage(c.voltage[static_cast<size_t>(i)]);
}

void toProto(const DriveFeedbackFrame& f, v3::DriveFeedback* fb) {
  fb->set_sequence(f.sequence);
  fb->set_emulator_time_ns(f.drive_time_ns);
  fb->mutable_encoder_counts()->Reserve(f.joint_count);
  fb->mutable_status()->Reserve(f.joint_count);
  for (int i = 0; i < f.joint_count; ++i) {
    fb->add_encoder_counts(f.encoder_counts[static_cast<size_t>(i)]);
    fb->add_status(f.status[static_cast<size_t>(i)]);
  }
  fb->mutable_sensors()->Reserve(f.sensor_count);
  for (int i = 0; i < f.sensor_count; ++i) {
    const SensorSample& s = f.sensors[static_cast<size_t>(i)];
    auto* out = fb->add_sensors();
    out->set_valid(s.valid);
    out->set_sample_time_ns(s.sample_time_ns);
    out->mutable_values()->Reserve(s.value_count);
    for (int v = 0; v < s.value_count; ++v) out->add_values(s.values[static_cast<size_t>(v)]);
  }
  fb->set_fault_word(f.fault_word);
}

void toProto(const SensorInfo& s, v3::SensorInfo* w) {
  w->set_kind(s.kind);
  w->set_name(s.name);
  w->set_mounted_on(s.mounted_on);
  w->set_frame(s.frame);
  w->set_rate_hz(s.rate_hz);
  w->set_latency_s(s.latency_s);
  for (const auto& c : s.channels) w->add_channels(c);
  for (const auto& u : s.units) w->add_units(u);
}

SensorInfo fromProto(const v3::SensorInfo& w) {
  return {w.kind(),
          w.name(),
          w.mounted_on(),
          w.frame(),
          w.rate_hz(),
          w.latency_s(),
          {w.channels().begin(), w.channels().end()},
          {w.units().begin(), w.units().end()}};
}

bool fromProto(const v3::DriveCommand& c, DriveCommandFrame& command, WireError& error) {
  if (c.voltage_size() > 0 && c.torque_permille_size() > 0) {
    error = {ErrorCode::kInvalidArgument,
             "command carries both voltages and digital torques; the drives take one"};
    return false;
  }
  const bool digital = c.torque_permille_size() > 0;
  const int n = digital ? c.torque_permille_size() : c.voltage_size();
  if (n > kMaxJoints) {
    error = {ErrorCode::kWrongJointCount, "command carries more values than any robot has joints"};
    return false;
  }
  command.sequence = c.sequence();
  command.controller_time_ns = c.controller_time_ns();
  command.enable = c.enable();
  command.fault_reset = c.fault_reset();
  command.joint_count = n;
  command.interface = digital ? CommandInterface::kDigitalTorque : CommandInterface::kAnalogVoltage;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (digital) {
      command.torque_permille[k] = c.torque_permille(i);
    } else {
      command.voltage[k] = c.voltage(i);
    }
  }
  return true;
}

bool fromProto(const v3::DriveFeedback& fb, DriveFeedbackFrame& f, WireError& error) {
  if (fb.encoder_counts_size() > kMaxJoints || fb.status_size() != fb.encoder_counts_size()) {
    error = {ErrorCode::kWrongJointCount, "feedback joint arrays are inconsistent"};
    return false;
  }
  if (fb.sensors_size() > kMaxSensors) {
    error = {ErrorCode::kOutOfRange,
             "feedback carries more sensor samples than " + std::to_string(kMaxSensors)};
    return false;
  }
  for (const auto& s : fb.sensors()) {
    if (s.values_size() > kMaxSensorValues) {
      error = {ErrorCode::kOutOfRange,
               "a sensor sample carries more values than " + std::to_string(kMaxSensorValues)};
      return false;
    }
  }
  f.sequence = fb.sequence();
  f.drive_time_ns = fb.emulator_time_ns();
  f.joint_count = fb.encoder_counts_size();
  for (int i = 0; i < f.joint_count; ++i) {
    f.encoder_counts[static_cast<size_t>(i)] = fb.encoder_counts(i);
    f.status[static_cast<size_t>(i)] = fb.status(i);
  }
  f.sensor_count = fb.sensors_size();
  for (int i = 0; i < f.sensor_count; ++i) {
    const auto& in = fb.sensors(i);
    SensorSample& s = f.sensors[static_cast<size_t>(i)];
    s.valid = in.valid();
    s.sample_time_ns = in.sample_time_ns();
    s.value_count = in.values_size();
    for (int v = 0; v < s.value_count; ++v) s.values[static_cast<size_t>(v)] = in.values(v);
  }
  f.fault_word = fb.fault_word();
  return true;
}

}  // namespace hil
