#include "hil/session/session_convert.h"

namespace hil {
namespace {

// A status field as it is (a number, a string), or the enum it is on the other side.
template <typename T>
const T& toWire(const T& v) {
  return v;
}
template <typename T>
const T& fromWire(const T& v) {
  return v;
}

v3::TimingMode toWire(TimingMode m) {
  return m == TimingMode::kRealtime ? v3::TIMING_MODE_REALTIME : v3::TIMING_MODE_LOCKSTEP;
}

v3::ServerKind toWire(ServerKind k) {
  return k == ServerKind::kBridge     ? v3::SERVER_KIND_BRIDGE
         : k == ServerKind::kEmulator ? v3::SERVER_KIND_EMULATOR
                                      : v3::SERVER_KIND_UNSPECIFIED;
}

TimingMode fromWire(v3::TimingMode m) {
  return m == v3::TIMING_MODE_REALTIME ? TimingMode::kRealtime : TimingMode::kLockstep;
}

ServerKind fromWire(v3::ServerKind k) {
  return k == v3::SERVER_KIND_BRIDGE     ? ServerKind::kBridge
         : k == v3::SERVER_KIND_EMULATOR ? ServerKind::kEmulator
                                         : ServerKind::kUnspecified;
}

}  // namespace

void toProto(const DaemonStatus& s, v3::StatusReply* o) {
#define HIL_ARM_STATUS_FIELD(type, name, initial) o->set_##name(toWire(s.name));
#include "hil_arm/status_fields.h"
  for (size_t code = 0; code < kErrorCodeCount; ++code) {
    if (s.errors[code] == 0) continue;
    auto* e = o->add_errors();
    e->set_code(static_cast<v3::ErrorCode>(code));
    e->set_count(s.errors[code]);
  }
}

DaemonStatus fromProto(const v3::StatusReply& o) {
  DaemonStatus s;
#define HIL_ARM_STATUS_FIELD(type, name, initial) s.name = fromWire(o.name());
#include "hil_arm/status_fields.h"
  for (const auto& e : o.errors()) {
    const auto code = static_cast<size_t>(e.code());
    if (code < kErrorCodeCount) s.errors[code] = e.count();
  }
  return s;
}

TruthPage fromProto(const v3::GroundTruthReply& g) {
  TruthPage p;
  p.next_step = g.next_step();
  p.oldest_available = g.oldest_available();
  p.more = g.more();
  p.joint_stiffness_nm_per_rad.assign(g.joint_stiffness_nm_per_rad().begin(),
                                      g.joint_stiffness_nm_per_rad().end());
  p.samples.reserve(static_cast<size_t>(g.samples_size()));
  for (const auto& s : g.samples()) {
    p.samples.push_back({s.step(),
                         s.time_ns(),
                         {s.link_position_rad().begin(), s.link_position_rad().end()},
                         {s.motor_position_rad().begin(), s.motor_position_rad().end()},
                         Eigen::Vector3d(s.flange_position_m().x(), s.flange_position_m().y(),
                                         s.flange_position_m().z())});
  }
  return p;
}

RecordingState fromProto(const v3::RecordingReply& r) {
  return {r.recording(), r.path(),      r.entries(),    r.bytes(),
          r.part(),      r.part_path(), r.stop_reason()};
}

EventPage fromProto(const v3::EventsReply& e) {
  EventPage p;
  p.last_sequence = e.last_sequence();
  p.events.reserve(static_cast<size_t>(e.events_size()));
  for (const auto& x : e.events()) p.events.push_back({x.sequence(), x.step(), x.text()});
  return p;
}

}  // namespace hil
