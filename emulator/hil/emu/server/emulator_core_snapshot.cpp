// EmulatorCore's snapshot: a header that says what it fits, then every piece of mutable
// state in one fixed order (visitState, the only list of it).
#include <cstring>

#include "hil/emu/server/emulator_core.h"

namespace hil::emu {
namespace {

constexpr char kSnapshotMagic[8] = {'H', 'I', 'L', 'S', 'N', 'A', 'P', '\n'};

// Laid out without padding: it is written and read as bytes.
struct SnapshotHeader {
  char magic[8] = {};
  uint32_t version = 0;
  int32_t joints = 0;
  int32_t sensor_samples = 0;
  uint32_t faults = 0;
  int64_t period_ns = 0;
  uint64_t step = 0;
  uint64_t faults_fingerprint = 0;  // FaultInjector::fingerprint()
  uint64_t checksum = 0;            // FNV-1a over the state after the header
};
static_assert(sizeof(SnapshotHeader) == 56);

uint64_t fnv1a(std::span<const uint8_t> bytes) {
  return hil::fnv1a(bytes.data(), bytes.size());
}

}  // namespace

std::vector<uint8_t> EmulatorCore::snapshot() const {
  std::vector<uint8_t> out;
  snapshotInto(out);
  return out;
}

// With the rings at their fullest: the delay line, the drive channel, the sensors' queues.
size_t EmulatorCore::snapshotCapacity() const {
  StateArchive a = StateArchive::bounding();
  const_cast<EmulatorCore*>(this)->visitState(a);  // bounding reads nothing, writes nothing
  return sizeof(SnapshotHeader) + a.offset();
}

void EmulatorCore::snapshotInto(std::vector<uint8_t>& out) const {
  SnapshotHeader h;
  std::memcpy(h.magic, kSnapshotMagic, sizeof h.magic);
  h.version = kSnapshotVersion;
  h.joints = dof();
  h.sensor_samples = static_cast<int32_t>(sensor_infos_.size());
  h.faults = static_cast<uint32_t>(faults_.size());
  h.period_ns = config_.control_period_ns;
  h.step = state_.step;
  h.faults_fingerprint = faults_.fingerprint();
  out.assign(sizeof h, 0);
  StateArchive a = StateArchive::saving(out);
  // Saving reads the fields only; one visit function serves both directions.
  const_cast<EmulatorCore*>(this)->visitState(a);
  h.checksum = fnv1a(std::span<const uint8_t>(out).subspan(sizeof h));
  std::memcpy(out.data(), &h, sizeof h);
}

bool EmulatorCore::restore(std::span<const uint8_t> bytes, WireError& error) {
  SnapshotHeader h;
  if (bytes.size() < sizeof h) {
    error = {ErrorCode::kInvalidArgument,
             "snapshot of " + std::to_string(bytes.size()) + " bytes: shorter than its header"};
    return false;
  }
  std::memcpy(&h, bytes.data(), sizeof h);
  const auto body = bytes.subspan(sizeof h);
  std::string why;
  if (std::memcmp(h.magic, kSnapshotMagic, sizeof h.magic) != 0) {
    why = "not an emulator snapshot";
  } else if (h.version != kSnapshotVersion) {
    why = "snapshot format " + std::to_string(h.version) + ", this emulator reads format " +
          std::to_string(kSnapshotVersion);
  } else if (h.joints != dof() || h.sensor_samples != static_cast<int32_t>(sensor_infos_.size()) ||
             h.period_ns != config_.control_period_ns) {
    why = "snapshot of an arm with " + std::to_string(h.joints) + " joints, " +
          std::to_string(h.sensor_samples) + " sensor samples, a " + std::to_string(h.period_ns) +
          " ns period: this scenario has " + std::to_string(dof()) + ", " +
          std::to_string(sensor_infos_.size()) + ", " + std::to_string(config_.control_period_ns);
  } else if (h.faults != faults_.size()) {
    why = "snapshot taken with " + std::to_string(h.faults) + " scheduled faults, " +
          std::to_string(faults_.size()) + " are set (set the same fault schedule first)";
  } else if (h.faults_fingerprint != faults_.fingerprint()) {
    why =
        "snapshot taken with another fault schedule or channel latency than the one set "
        "(set the same fault schedule first)";
  } else if (fnv1a(body) != h.checksum) {
    why = "snapshot damaged (its checksum does not match)";
  }
  if (why.empty()) {
    const std::vector<uint8_t> before = snapshot();
    StateArchive a = StateArchive::loading(body);
    visitState(a);
    if (a.ok() && a.atEnd()) return true;
    StateArchive back = StateArchive::loading(std::span<const uint8_t>(before).subspan(sizeof h));
    visitState(back);  // a layout this build does not have: back to where it was
    why =
        "snapshot's state does not fit this emulator's (" + std::to_string(body.size()) + " bytes)";
  }
  error = {ErrorCode::kInvalidArgument, why};
  return false;
}

// Transient signals (a restart or a watchdog trip not yet taken) are not state: the
// server takes them in the request that raised them.
void EmulatorCore::visitState(StateArchive& a) {
  a(state_), a(input_), a(command_), a(fresh_command_), a(enabled_), a(last_sequence_);
  a(drive_status_), a(received_), a(received_valid_), a(received_for_step_);
  a(stuck_setpoint_), a(feedback_), a(counters_), a(latch_), a(success_);
  watchdog_.visitState(a);
  channel_.visitState(a);
  faults_.visitState(a);
  sensor_faults_->visitState(a);
  delay_line_.visitState(a);
  for (const auto& s : sensors_) s->visitState(a);
  visitWrench(a);
  bool measured_delivered = delivered_ == &feedback_;
  a(measured_delivered);
  // The newest ground truth (what telemetry reports for the snapshot's period); the
  // history restarts from it.
  TruthSample newest = history_.at(history_.newest());
  a(newest);
  if (!a.isLoading() || !a.ok()) return;
  delivered_ = measured_delivered ? &feedback_ : &delay_line_.delivered();
  history_.clear();
  history_.push(newest);
  restart_pending_ = false;
}

void EmulatorCore::visitWrench(StateArchive& a) {
  WrenchProfile& w = wrench_;
  a(w.shape), a(w.force_n), a(w.frequency_hz), a(w.steps), a(w.step_ns), a(w.link);
  a(w.point_in_link), a(w.start_ns), a(w.duration_ns);
  uint64_t samples = w.table.size();
  a(samples);
  if (a.isLoading()) {
    // A count larger than the bytes left cannot be right: refused before resizing.
    if (!a.ok() || samples > a.remaining() / sizeof(WrenchProfile::Sample)) return a.fail();
    w.table.resize(static_cast<size_t>(samples));
  }
  a.bytes(w.table.data(), w.table.size() * sizeof(WrenchProfile::Sample));
}

}  // namespace hil::emu
