#pragma once
// What the session sets around the arm while it runs: the payload at the flange and an
// external force profile (the displacement probe is one of the instruments). One error
// style: false and why, nothing changed.
#include <cstdint>

#include "hil/emu/disturbances/wrench_profile.h"
#include "hil/emu/plant/plant_state.h"
#include "hil/util/state_archive.h"
#include "hil/wire/error_code.h"

namespace hil::emu {

class SessionScenario {
 public:
  static constexpr double kMaxPayloadKg = 50.0;
  explicit SessionScenario(int dof) : dof_(dof) {}

  // A payload at the flange, within [0, kMaxPayloadKg], into `state`.
  static bool setPayload(double mass_kg, PlantState& state, WireError& error);
  // From the profile's start time on (`now_ns`, if that has passed), until replaced; on
  // a link of the arm (or the flange).
  bool setWrench(WrenchProfile profile, int64_t now_ns, WireError& error);
  const WrenchProfile& wrench() const { return wrench_; }
  // Undisturbed again (a reset): the payload stays attached.
  void clearWrench() { wrench_ = WrenchProfile{}; }
  // The force over the period that starts at `time_ns`: its value then (zero-order hold).
  void applyForce(int64_t time_ns, PlantInput& in) const;

  void visitState(StateArchive& a);

 private:
  int dof_;
  WrenchProfile wrench_;
};

}  // namespace hil::emu
