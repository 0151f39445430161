#include "hil/emu/server/session_scenario.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace hil::emu {

bool SessionScenario::setPayload(double mass_kg, PlantState& state, WireError& error) {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0 || mass_kg > kMaxPayloadKg) {
    error = {ErrorCode::kOutOfRange, "payload " + std::to_string(mass_kg) +
                                         " kg asked: the mass must be finite and within [0, " +
                                         std::to_string(kMaxPayloadKg) + "] kg"};
    return false;
  }
  state.payload_kg = mass_kg;
  return true;
}

bool SessionScenario::setWrench(WrenchProfile profile, int64_t now_ns, WireError& error) {
  if (profile.link < -1 || profile.link >= dof_) {
    error = {ErrorCode::kOutOfRange, "wrench asks for link " + std::to_string(profile.link + 1) +
                                         ": the link must be 0 (flange) or 1-" +
                                         std::to_string(dof_)};
    return false;
  }
  profile.start_ns = std::max(profile.start_ns, now_ns);
  wrench_ = std::move(profile);
  return true;
}

void SessionScenario::applyForce(int64_t time_ns, PlantInput& in) const {
  in.flange_force = wrench_.at(time_ns);
  in.force_link = wrench_.link;
  in.force_point = wrench_.point_in_link;
}

void SessionScenario::visitState(StateArchive& a) {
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
