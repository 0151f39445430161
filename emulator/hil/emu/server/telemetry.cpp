#include "hil/emu/server/telemetry.h"

#include <google/protobuf/arena.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "hil/net/socket_factory.h"
#include "hil/session/fault_convert.h"
#include "hil/util/yaml_reader.h"
#include "hil/v3/session.pb.h"
#include "hil/v3/telemetry.pb.h"
#include "hil/wire/drive_convert.h"

namespace hil::emu {
namespace {

constexpr size_t kArenaBytes = 64 * 1024;

// Every .proto file a message depends on, dependencies first: the schema a recording
// carries so that any reader can decode it without our sources.
void addFile(const google::protobuf::FileDescriptor* f, std::set<std::string>& seen,
             google::protobuf::FileDescriptorSet& out) {
  if (!seen.insert(f->name()).second) return;
  for (int i = 0; i < f->dependency_count(); ++i) addFile(f->dependency(i), seen, out);
  f->CopyTo(out.add_file());
}

}  // namespace

// The arena's first block is ours, so filling and serializing a PeriodRecord per period
// does not ask the heap for memory (as in the drive codec).
struct Telemetry::Impl {
  std::vector<char> block = std::vector<char>(kArenaBytes);
  google::protobuf::Arena arena{[this] {
    google::protobuf::ArenaOptions o;
    o.initial_block = block.data();
    o.initial_block_size = block.size();
    return o;
  }()};
  std::array<uint8_t, 8192 + 16> entry{};
};

Telemetry::Telemetry(zmq::context_t& ctx, const std::string& endpoint, const EmulatorCore& core,
                     std::string config_path, uint32_t watchdog_periods, int batch,
                     const net::Security& security)
    : impl_(std::make_unique<Impl>()),
      core_(core),
      endpoint_(endpoint),
      config_path_(std::move(config_path)),
      watchdog_periods_(watchdog_periods),
      batch_(std::max(1, batch)),
      batch_bytes_(static_cast<size_t>(std::max(1, batch)) * (8192 + 16)) {
  if (!endpoint_.empty()) {
    pub_ = std::make_unique<zmq::socket_t>(
        net::makeSocket(ctx, zmq::socket_type::pub, net::telemetryLimits(), security));
    net::bindOrThrow(*pub_, endpoint_, "telemetry", security);
  }
}

Telemetry::~Telemetry() = default;

void Telemetry::onPeriod() {
  ++sequence_;
  impl_->arena.Reset();
  auto* r = google::protobuf::Arena::CreateMessage<v3::PeriodRecord>(&impl_->arena);
  r->set_sequence(sequence_);
  const PlantState& s = core_.state();
  r->set_step(s.step);
  toProto(core_.appliedCommand(), r->mutable_command());
  toProto(core_.feedback(), r->mutable_feedback());
  if (core_.commandReceived()) {
    toProto(core_.receivedCommand(), r->mutable_received());
    r->set_command_received(true);
  }
  const int n = core_.dof();
  r->mutable_link_position_rad()->Reserve(n);
  r->mutable_motor_position_rad()->Reserve(n);
  for (int i = 0; i < n; ++i) {
    r->add_link_position_rad(s.q[static_cast<size_t>(i)]);
    r->add_motor_position_rad(s.phi[static_cast<size_t>(i)]);
  }
  const TruthSample& t = core_.history().at(core_.history().newest());
  r->mutable_flange_position_m()->set_x(t.flange[0]);
  r->mutable_flange_position_m()->set_y(t.flange[1]);
  r->mutable_flange_position_m()->set_z(t.flange[2]);
  const size_t size = r->ByteSizeLong();
  if (size > latest_.size()) return;  // cannot happen for kMaxJoints joints
  r->SerializeWithCachedSizesToArray(latest_.data());
  latest_size_ = size;
  if (pub_) {
    // TelemetryBatch.records (field 1, length-delimited) around the record's bytes.
    uint8_t* b = batch_bytes_.data() + batch_size_;
    size_t k = 0;
    b[k++] = 0x0a;
    k += putVarint(size, b + k);
    std::memcpy(b + k, latest_.data(), size);
    batch_size_ += k + size;
    if (++batched_ >= batch_) flush();
  }
  if (recorder_.active()) {
    // RecordingEntry.period (field 2, length-delimited) around the same bytes.
    uint8_t* e = impl_->entry.data();
    size_t k = 0;
    e[k++] = 0x12;
    k += putVarint(size, e + k);
    std::memcpy(e + k, latest_.data(), size);
    (void)recorder_.write({e, k + size});
  }
}

void Telemetry::flush() {
  recorder_.flushIfDue();
  if (!pub_ || batched_ == 0) return;
  // PUB never blocks: an observer whose queue is full misses this batch, and sees the
  // gap in the sequence numbers.
  (void)pub_->send(zmq::const_buffer(batch_bytes_.data(), batch_size_), zmq::send_flags::dontwait);
  batched_ = 0;
  batch_size_ = 0;
}

void Telemetry::onDrive(DriveEventKind kind, const std::string& client, const WireError* error,
                        std::span<const uint8_t> raw) {
  if (!recorder_.active()) return;
  v3::RecordingEntry e;
  auto* d = e.mutable_drive();
  d->set_step(core_.state().step);
  d->set_kind(static_cast<v3::DriveEvent::Kind>(kind));
  d->set_client_name(client);
  if (error) {
    d->mutable_error()->set_code(static_cast<v3::ErrorCode>(error->code));
    d->mutable_error()->set_message(error->message);
  }
  d->set_raw(raw.data(), raw.size());
  const std::string bytes = e.SerializeAsString();
  (void)recorder_.write({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

void Telemetry::onSession(std::span<const uint8_t> request, bool ok, const std::string& error) {
  if (!recorder_.active()) return;
  reserveSnapshot();  // a wrench's table may have grown the state
  v3::RecordingEntry e;
  auto* s = e.mutable_session();
  s->set_step(core_.state().step);
  s->set_request(request.data(), request.size());
  s->set_ok(ok);
  s->set_error(error);
  const std::string bytes = e.SerializeAsString();
  (void)recorder_.write({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

// A part's header: what any reader needs to decode it, and what a replay needs to
// rebuild the emulator (its config, timing, payload, watchdog).
std::string Telemetry::recordingHeader(uint32_t part) const {
  v3::RecordingEntry e;
  auto* h = e.mutable_header();
  std::set<std::string> seen;
  addFile(v3::RecordingEntry::descriptor()->file(), seen, *h->mutable_schema());
  addFile(v3::SessionRequest::descriptor()->file(), seen, *h->mutable_schema());
  h->set_emulator_config_path(config_path_);
  h->set_emulator_config_yaml(config_yaml_);
  h->set_timing_mode(core_.config().timing_mode == TimingMode::kRealtime
                         ? v3::TIMING_MODE_REALTIME
                         : v3::TIMING_MODE_LOCKSTEP);
  h->set_control_period_ns(core_.config().plant.period_ns);
  h->set_started_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count());
  h->set_first_step(core_.state().step);
  h->set_payload_kg(core_.payload());
  h->set_watchdog_periods(watchdog_periods_);
  for (const SensorInfo& info : core_.handshake().sensors) toProto(info, h->add_sensors());
  h->set_command_interface(core_.handshake().command_interface == CommandInterface::kDigitalTorque
                               ? v3::COMMAND_INTERFACE_DIGITAL_TORQUE
                               : v3::COMMAND_INTERFACE_ANALOG_VOLTAGE);
  h->set_part(part);
  h->set_first_part_path(recorder_.path());
  h->set_first_sequence(sequence_ + 1);
  return e.SerializeAsString();
}

// What every part starts with: its header, then the schedule armed now (from --faults,
// the config or a session) as a session event, so that a replay arms the same faults,
// then the emulator's state (partState), from which a replay goes on.
std::vector<std::string> Telemetry::partStart(uint32_t part) const {
  std::vector<std::string> entries{recordingHeader(part)};
  if (!core_.faultScheduleText().faults.empty()) {
    v3::RecordingEntry e;
    auto* s = e.mutable_session();
    v3::SessionRequest req;
    toProto(core_.faultScheduleText(), req.mutable_set_fault_schedule());
    s->set_step(core_.state().step);
    s->set_request(req.SerializeAsString());
    s->set_ok(true);
    entries.push_back(e.SerializeAsString());
  }
  return entries;
}

// RecordingEntry.snapshot (an EmulatorSnapshot) by hand, into the reserved buffers, as
// the periods are. A later part begins because an entry did not fit the last one: the
// state already holds that entry's effect (includes_next_entry).
std::span<const uint8_t> Telemetry::partState(uint32_t part) {
  core_.snapshotInto(snapshot_state_);
  uint8_t head[48];
  size_t n = 0;
  head[n++] = 0x08;  // format_version
  n += putVarint(EmulatorCore::kSnapshotVersion, head + n);
  head[n++] = 0x10;  // step
  n += putVarint(core_.state().step, head + n);
  head[n++] = 0x1a;  // state
  n += putVarint(snapshot_state_.size(), head + n);
  const uint8_t tail[2] = {0x20, 1};  // includes_next_entry
  const size_t tail_size = part > 0 ? 2 : 0;
  uint8_t outer[11];
  outer[0] = 0x2a;  // RecordingEntry.snapshot
  const size_t m = 1 + putVarint(n + snapshot_state_.size() + tail_size, outer + 1);
  snapshot_entry_.assign(outer, outer + m);
  snapshot_entry_.insert(snapshot_entry_.end(), head, head + n);
  snapshot_entry_.insert(snapshot_entry_.end(), snapshot_state_.begin(), snapshot_state_.end());
  snapshot_entry_.insert(snapshot_entry_.end(), tail, tail + tail_size);
  return snapshot_entry_;
}

void Telemetry::reserveSnapshot() {
  const size_t bytes = core_.snapshotCapacity();
  snapshot_state_.reserve(bytes);
  snapshot_entry_.reserve(bytes + 64);
}

void Telemetry::startRecording(const std::string& path, const RecordingLimits& limits) {
  config_yaml_ = YamlReader::selfContainedText(config_path_);
  reserveSnapshot();
  recorder_.open(
      path, [this](uint32_t part) { return partStart(part); }, limits,
      [this](uint32_t part) { return partState(part); });
}

}  // namespace hil::emu
