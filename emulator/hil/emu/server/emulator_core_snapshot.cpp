// EmulatorCore's snapshot: a header that says what it fits, then every piece of mutable
// state in one fixed order (visitState, the only list of it).
#include <cstddef>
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
// Format 1's plant state is PlantState without its joint torques: they must stay last.
static_assert(offsetof(PlantState, joint_torque) + sizeof(JointArray) == sizeof(PlantState));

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
  // Bounding reads nothing, writes nothing.
  const_cast<EmulatorCore*>(this)->visitState(a, kSnapshotVersion);
  return sizeof(SnapshotHeader) + a.offset();
}

void EmulatorCore::snapshotInto(std::vector<uint8_t>& out) const {
  SnapshotHeader h;
  std::memcpy(h.magic, kSnapshotMagic, sizeof h.magic);
  h.version = kSnapshotVersion;
  h.joints = dof();
  h.sensor_samples = static_cast<int32_t>(instruments_.sensorInfos().size());
  h.faults = static_cast<uint32_t>(faults_.size());
  h.period_ns = config_.plant.period_ns;
  h.step = state_.step;
  h.faults_fingerprint = faults_.fingerprint();
  out.assign(sizeof h, 0);
  StateArchive a = StateArchive::saving(out);
  // Saving reads the fields only; one visit function serves both directions.
  const_cast<EmulatorCore*>(this)->visitState(a, kSnapshotVersion);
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
  } else if (h.version < 1 || h.version > kSnapshotVersion) {
    why = "snapshot format " + std::to_string(h.version) + ", this emulator reads formats 1 to " +
          std::to_string(kSnapshotVersion);
  } else if (h.joints != dof() ||
             h.sensor_samples != static_cast<int32_t>(instruments_.sensorInfos().size()) ||
             h.period_ns != config_.plant.period_ns) {
    why = "snapshot of an arm with " + std::to_string(h.joints) + " joints, " +
          std::to_string(h.sensor_samples) + " sensor samples, a " + std::to_string(h.period_ns) +
          " ns period: this scenario has " + std::to_string(dof()) + ", " +
          std::to_string(instruments_.sensorInfos().size()) + ", " +
          std::to_string(config_.plant.period_ns);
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
    visitState(a, h.version);
    if (a.ok() && a.atEnd()) return true;
    StateArchive back = StateArchive::loading(std::span<const uint8_t>(before).subspan(sizeof h));
    visitState(back, kSnapshotVersion);  // a layout this build does not have: back to where it was
    why =
        "snapshot's state does not fit this emulator's (" + std::to_string(body.size()) + " bytes)";
  }
  error = {ErrorCode::kInvalidArgument, why};
  return false;
}

// Transient signals (a restart or a watchdog trip not yet taken) are not state: the
// server takes them in the request that raised them. Format 1 had the plant's state
// without its joint torques (an output of the step: the next step writes them), and the
// last period's plant input and whether its command was fresh, neither read back.
void EmulatorCore::visitState(StateArchive& a, uint32_t format) {
  if (format == 1) {
    a.bytes(&state_, offsetof(PlantState, joint_torque));
    state_.joint_torque = {};
    a.skip(sizeof(PlantInput));
  } else {
    a(state_);
  }
  drives_.visitCommandState(a, format);
  instruments_.visitFeedback(a);
  drives_.visitSupervisionState(a);
  faults_.visitState(a);
  instruments_.visitState(a);
  scenario_.visitState(a);
  instruments_.visitDelivered(a);
  // The newest ground truth (what telemetry reports for the snapshot's period); the
  // history restarts from it.
  TruthSample newest = history_.at(history_.newest());
  a(newest);
  if (!a.isLoading() || !a.ok()) return;
  history_.clear();
  history_.push(newest);
  restart_pending_ = false;
}

}  // namespace hil::emu
