#include "hil/emu/server/session_job.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace hil::emu {
namespace {

std::array<double, 3> xyz(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

bool finiteWithin(const Eigen::Vector3d& v, double limit) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= limit;
}

bool shapeOf(session::WrenchShape s, WrenchProfile::Shape& out) {
  using S = session::WrenchShape;
  switch (s) {
    case S::kNone:
      return out = WrenchProfile::Shape::kNone, true;
    case S::kConstant:
      return out = WrenchProfile::Shape::kConstant, true;
    case S::kSinusoid:
      return out = WrenchProfile::Shape::kSinusoid, true;
    case S::kSquare:
      return out = WrenchProfile::Shape::kSquare, true;
    case S::kSteps:
      return out = WrenchProfile::Shape::kSteps, true;
    case S::kTable:
      return out = WrenchProfile::Shape::kTable, true;
    case S::kUnspecified:
      break;
  }
  return false;
}

// The table of a wrench, checked as it is translated (up to 100000 samples: off the loop).
bool tableOf(const session::WrenchSetting& p, WrenchProfile& w, WireError& e) {
  if (p.table.empty() || p.table.size() > 100'000) {
    e = {ErrorCode::kOutOfRange, "a table wrench needs 1 to 100000 samples"};
    return false;
  }
  w.table.reserve(p.table.size());
  for (const auto& s : p.table) {
    const int64_t t =
        std::isfinite(s.t_s) && s.t_s >= 0.0 && s.t_s < 1e6 ? std::llround(s.t_s * 1e9) : -1;
    if (t < 0 || (!w.table.empty() && t <= w.table.back().t_ns) ||
        !finiteWithin(s.force_n, 1000.0)) {
      e = {ErrorCode::kOutOfRange,
           "table wrench sample " + std::to_string(w.table.size() + 1) +
               ": times must be finite, >= 0 and increasing, forces finite within +-1000 N"};
      return false;
    }
    w.table.push_back({t, xyz(s.force_n)});
  }
  return true;
}

// A wrench request in plain form, checked in everything that does not depend on the
// robot (its link count is checked on the loop thread).
bool wrenchOf(const session::WrenchSetting& p, WrenchProfile& w, WireError& e) {
  if (!shapeOf(p.shape, w.shape)) {
    e = {ErrorCode::kInvalidArgument,
         "wrench shape must be none, constant, sinusoid, square, steps or table"};
    return false;
  }
  if (w.shape == WrenchProfile::Shape::kSteps) {
    if (p.step_count < 1 || p.step_count > 1000 || !std::isfinite(p.step_duration_s) ||
        p.step_duration_s <= 0.0 || p.step_duration_s > 3600.0) {
      e = {ErrorCode::kOutOfRange, "a steps wrench needs 1-1000 steps of (0, 3600] s"};
      return false;
    }
    w.steps = static_cast<int>(p.step_count);
    w.step_ns = std::llround(p.step_duration_s * 1e9);
  }
  if (w.shape == WrenchProfile::Shape::kTable && !tableOf(p, w, e)) return false;
  if (!finiteWithin(p.point_in_link_m, 3.0)) {
    e = {ErrorCode::kOutOfRange, "wrench point_in_link_m must be finite and within 3 m"};
    return false;
  }
  if (!finiteWithin(p.force_n, 1000.0)) {
    e = {ErrorCode::kOutOfRange, "wrench force components must be finite and within +-1000 N"};
    return false;
  }
  const bool periodic =
      w.shape == WrenchProfile::Shape::kSinusoid || w.shape == WrenchProfile::Shape::kSquare;
  if (!std::isfinite(p.frequency_hz) || p.frequency_hz < 0.0 || p.frequency_hz > 1000.0 ||
      (periodic && p.frequency_hz == 0.0)) {
    e = {ErrorCode::kOutOfRange,
         "wrench frequency must be within (0, 1000] Hz for a periodic shape"};
    return false;
  }
  if (!std::isfinite(p.duration_s) || p.duration_s < 0.0 || p.duration_s > 1e6) {
    e = {ErrorCode::kOutOfRange, "wrench duration must be finite and >= 0 s"};
    return false;
  }
  w.link = static_cast<int>(std::min<uint32_t>(p.link, 1000)) - 1;  // no overflow; the core checks
  w.point_in_link = xyz(p.point_in_link_m);
  w.force_n = xyz(p.force_n);
  w.frequency_hz = p.frequency_hz;
  w.start_ns = p.start_time_ns;  // the loop moves a past start to now
  w.duration_ns = std::llround(p.duration_s * 1e9);
  return true;
}

TruthState plain(const TruthSample& t, int dof) {
  const auto n = static_cast<size_t>(dof);
  return {t.step, t.time_ns, std::vector<double>(t.q.begin(), t.q.begin() + n),
          std::vector<double>(t.phi.begin(), t.phi.begin() + n),
          Eigen::Vector3d(t.flange[0], t.flange[1], t.flange[2])};
}

}  // namespace

void SessionJob::prepare(const session::Request& request) {
  truth.clear();
  wrench = WrenchProfile{};
  wrench_ok = false;
  if (const auto* w = std::get_if<session::WrenchRequest>(&request)) {
    wrench_ok = wrenchOf(w->profile, wrench, wrench_error);
  }
}

void SessionJob::finish(session::Reply& reply) const {
  auto* page = std::get_if<TruthPage>(&reply);
  if (truth.empty() || !page) return;
  page->samples.reserve(truth.size());
  for (const TruthSample& t : truth) page->samples.push_back(plain(t, truth_joints));
}

}  // namespace hil::emu
