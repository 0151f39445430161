#include "hil/emu/server/session_job.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace hil::emu {
namespace {

bool finiteWithin(const v3::Vector3& v, double limit) {
  for (double c : {v.x(), v.y(), v.z()}) {
    if (!std::isfinite(c) || std::abs(c) > limit) return false;
  }
  return true;
}

bool shapeOf(v3::WrenchProfile::Shape s, WrenchProfile::Shape& out) {
  switch (s) {
    case v3::WrenchProfile::SHAPE_NONE:
      return out = WrenchProfile::Shape::kNone, true;
    case v3::WrenchProfile::SHAPE_CONSTANT:
      return out = WrenchProfile::Shape::kConstant, true;
    case v3::WrenchProfile::SHAPE_SINUSOID:
      return out = WrenchProfile::Shape::kSinusoid, true;
    case v3::WrenchProfile::SHAPE_SQUARE:
      return out = WrenchProfile::Shape::kSquare, true;
    case v3::WrenchProfile::SHAPE_STEPS:
      return out = WrenchProfile::Shape::kSteps, true;
    case v3::WrenchProfile::SHAPE_TABLE:
      return out = WrenchProfile::Shape::kTable, true;
    default:
      return false;
  }
}

// The table of a wrench, checked as it is translated (up to 100000 samples: off the loop).
bool tableOf(const v3::WrenchProfile& p, WrenchProfile& w, WireError& e) {
  if (p.table_size() < 1 || p.table_size() > 100'000) {
    e = {ErrorCode::kOutOfRange, "a table wrench needs 1 to 100000 samples"};
    return false;
  }
  w.table.reserve(static_cast<size_t>(p.table_size()));
  for (const auto& s : p.table()) {
    const int64_t t = std::isfinite(s.t_s()) && s.t_s() >= 0.0 && s.t_s() < 1e6
                          ? std::llround(s.t_s() * 1e9)
                          : -1;
    if (t < 0 || (!w.table.empty() && t <= w.table.back().t_ns) ||
        !finiteWithin(s.force_n(), 1000.0)) {
      e = {ErrorCode::kOutOfRange,
           "table wrench sample " + std::to_string(w.table.size() + 1) +
               ": times must be finite, >= 0 and increasing, forces finite within +-1000 N"};
      return false;
    }
    w.table.push_back({t, {s.force_n().x(), s.force_n().y(), s.force_n().z()}});
  }
  return true;
}

// A wrench request in plain form, checked in everything that does not depend on the
// robot (its link count is checked on the loop thread).
bool wrenchOf(const v3::WrenchProfile& p, WrenchProfile& w, WireError& e) {
  if (!shapeOf(p.shape(), w.shape)) {
    e = {ErrorCode::kInvalidArgument,
         "wrench shape must be none, constant, sinusoid, square, steps or table"};
    return false;
  }
  if (w.shape == WrenchProfile::Shape::kSteps) {
    if (p.step_count() < 1 || p.step_count() > 1000 || !std::isfinite(p.step_duration_s()) ||
        p.step_duration_s() <= 0.0 || p.step_duration_s() > 3600.0) {
      e = {ErrorCode::kOutOfRange, "a steps wrench needs 1-1000 steps of (0, 3600] s"};
      return false;
    }
    w.steps = static_cast<int>(p.step_count());
    w.step_ns = std::llround(p.step_duration_s() * 1e9);
  }
  if (w.shape == WrenchProfile::Shape::kTable && !tableOf(p, w, e)) return false;
  if (!finiteWithin(p.point_in_link_m(), 3.0)) {
    e = {ErrorCode::kOutOfRange, "wrench point_in_link_m must be finite and within 3 m"};
    return false;
  }
  if (!finiteWithin(p.force_n(), 1000.0)) {
    e = {ErrorCode::kOutOfRange, "wrench force components must be finite and within +-1000 N"};
    return false;
  }
  const bool periodic =
      w.shape == WrenchProfile::Shape::kSinusoid || w.shape == WrenchProfile::Shape::kSquare;
  if (!std::isfinite(p.frequency_hz()) || p.frequency_hz() < 0.0 || p.frequency_hz() > 1000.0 ||
      (periodic && p.frequency_hz() == 0.0)) {
    e = {ErrorCode::kOutOfRange,
         "wrench frequency must be within (0, 1000] Hz for a periodic shape"};
    return false;
  }
  if (!std::isfinite(p.duration_s()) || p.duration_s() < 0.0 || p.duration_s() > 1e6) {
    e = {ErrorCode::kOutOfRange, "wrench duration must be finite and >= 0 s"};
    return false;
  }
  w.link =
      static_cast<int>(std::min<uint32_t>(p.link(), 1000)) - 1;  // no overflow; the core checks
  w.point_in_link = {p.point_in_link_m().x(), p.point_in_link_m().y(), p.point_in_link_m().z()};
  w.force_n = {p.force_n().x(), p.force_n().y(), p.force_n().z()};
  w.frequency_hz = p.frequency_hz();
  w.start_ns = p.start_time_ns();  // the loop moves a past start to now
  w.duration_ns = std::llround(p.duration_s() * 1e9);
  return true;
}

void fill(v3::GroundTruthSample& out, const TruthSample& t, int dof) {
  out.set_step(t.step);
  out.set_time_ns(t.time_ns);
  out.mutable_link_position_rad()->Reserve(dof);
  out.mutable_motor_position_rad()->Reserve(dof);
  for (int i = 0; i < dof; ++i) {
    out.add_link_position_rad(t.q[static_cast<size_t>(i)]);
    out.add_motor_position_rad(t.phi[static_cast<size_t>(i)]);
  }
  out.mutable_flange_position_m()->set_x(t.flange[0]);
  out.mutable_flange_position_m()->set_y(t.flange[1]);
  out.mutable_flange_position_m()->set_z(t.flange[2]);
}

}  // namespace

void SessionJob::prepare(const v3::SessionRequest& request) {
  truth.clear();
  wrench = WrenchProfile{};
  wrench_ok = false;
  if (request.has_set_wrench()) {
    wrench_ok = wrenchOf(request.set_wrench().profile(), wrench, wrench_error);
  }
}

void SessionJob::finish(v3::SessionReply& reply) const {
  if (truth.empty() || !reply.has_ground_truth()) return;
  auto* out = reply.mutable_ground_truth();
  out->mutable_samples()->Reserve(static_cast<int>(truth.size()));
  for (const TruthSample& t : truth) fill(*out->add_samples(), t, truth_joints);
}

}  // namespace hil::emu
