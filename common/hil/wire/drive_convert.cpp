#include "hil/wire/drive_convert.h"

#include <string>

namespace hil {
namespace {

void writeTracker(const TrackerFrame& f, v1::TrackerSample* t) {
  t->set_valid(f.valid);
  t->set_sample_time_ns(f.sample_time_ns);
  t->mutable_position_m()->set_x(f.position_m[0]);
  t->mutable_position_m()->set_y(f.position_m[1]);
  t->mutable_position_m()->set_z(f.position_m[2]);
  t->mutable_orientation()->set_w(f.orientation_wxyz[0]);
  t->mutable_orientation()->set_x(f.orientation_wxyz[1]);
  t->mutable_orientation()->set_y(f.orientation_wxyz[2]);
  t->mutable_orientation()->set_z(f.orientation_wxyz[3]);
}

void readTracker(const v1::TrackerSample& t, TrackerFrame& f) {
  f.valid = t.valid();
  f.sample_time_ns = t.sample_time_ns();
  f.position_m = {t.position_m().x(), t.position_m().y(), t.position_m().z()};
  f.orientation_wxyz = {t.orientation().w(), t.orientation().x(), t.orientation().y(),
                        t.orientation().z()};
}

}  // namespace

void toProto(const DriveCommandFrame& c, v1::DriveCommand* cmd) {
  cmd->set_sequence(c.sequence);
  cmd->set_controller_time_ns(c.controller_time_ns);
  cmd->set_enable(c.enable);
  cmd->set_fault_reset(c.fault_reset);
  cmd->mutable_voltage()->Reserve(c.joint_count);
  for (int i = 0; i < c.joint_count; ++i) cmd->add_voltage(c.voltage[static_cast<size_t>(i)]);
}

void toProto(const DriveFeedbackFrame& f, v1::DriveFeedback* fb) {
  fb->set_sequence(f.sequence);
  fb->set_emulator_time_ns(f.emulator_time_ns);
  fb->mutable_encoder_counts()->Reserve(f.joint_count);
  fb->mutable_status()->Reserve(f.joint_count);
  for (int i = 0; i < f.joint_count; ++i) {
    fb->add_encoder_counts(f.encoder_counts[static_cast<size_t>(i)]);
    fb->add_status(f.status[static_cast<size_t>(i)]);
  }
  writeTracker(f.tracker, fb->mutable_tracker());
  fb->mutable_worktable()->Reserve(f.worktable_count);
  for (int i = 0; i < f.worktable_count; ++i) {
    writeTracker(f.worktable[static_cast<size_t>(i)], fb->add_worktable());
  }
  if (f.probe.valid || f.probe.gap_m != 0.0) {
    fb->mutable_probe()->set_valid(f.probe.valid);
    fb->mutable_probe()->set_gap_m(f.probe.gap_m);
  }
  fb->set_fault_word(f.fault_word);
}

bool fromProto(const v1::DriveCommand& c, DriveCommandFrame& command, WireError& error) {
  if (c.voltage_size() > kMaxJoints) {
    error = {ErrorCode::kWrongJointCount,
             "command carries more voltages than any robot has joints"};
    return false;
  }
  command.sequence = c.sequence();
  command.controller_time_ns = c.controller_time_ns();
  command.enable = c.enable();
  command.fault_reset = c.fault_reset();
  command.joint_count = c.voltage_size();
  for (int i = 0; i < c.voltage_size(); ++i) command.voltage[static_cast<size_t>(i)] = c.voltage(i);
  return true;
}

bool fromProto(const v1::DriveFeedback& fb, DriveFeedbackFrame& f, WireError& error) {
  if (fb.encoder_counts_size() > kMaxJoints || fb.status_size() != fb.encoder_counts_size()) {
    error = {ErrorCode::kWrongJointCount, "feedback joint arrays are inconsistent"};
    return false;
  }
  if (fb.worktable_size() > kMaxWorktableTrackers) {
    error = {ErrorCode::kWrongJointCount, "feedback carries more worktable trackers than " +
                                              std::to_string(kMaxWorktableTrackers)};
    return false;
  }
  f.sequence = fb.sequence();
  f.emulator_time_ns = fb.emulator_time_ns();
  f.joint_count = fb.encoder_counts_size();
  for (int i = 0; i < f.joint_count; ++i) {
    f.encoder_counts[static_cast<size_t>(i)] = fb.encoder_counts(i);
    f.status[static_cast<size_t>(i)] = fb.status(i);
  }
  readTracker(fb.tracker(), f.tracker);
  f.worktable_count = fb.worktable_size();
  for (int i = 0; i < f.worktable_count; ++i) {
    readTracker(fb.worktable(i), f.worktable[static_cast<size_t>(i)]);
  }
  f.probe.valid = fb.probe().valid();
  f.probe.gap_m = fb.probe().gap_m();
  f.fault_word = fb.fault_word();
  return true;
}

}  // namespace hil
