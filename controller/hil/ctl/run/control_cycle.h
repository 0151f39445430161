#pragma once
// The cyclic part of a run, on the drive SDK (hil_arm::Robot): for every planned sample,
// read the state, supervise, ask the law, write the torques, log (libfranka's ControlLoop
// with the law as a callback). Any stop throws a hil_arm::Exception whose reason() says
// which (lost feedback, a fault word, a refused command, a supervisor limit, a log that
// cannot be written); the Robot has disabled the drives by then when the stop was its
// own (lost feedback, a fault), the caller does it otherwise.
#include <cstdint>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/run/cycle_log.h"
#include "hil/ctl/run/supervisor.h"
#include "hil_arm/robot.h"

namespace hil::ctl {

struct CycleParts {
  hil_arm::Robot& robot;
  ControlLaw& law;
  Supervisor& supervisor;
  CycleLog& log;
};

// What the cycle counts over the run.
struct CycleState {
  uint64_t saturated = 0;  // cycles with a command clipped at the drives' limit
};

// One cycle for reference sample `ref` (the k-th of the plan): sendCycle, finishCycle.
void runCycle(const CycleParts& parts, const ReferenceSample& ref, size_t k, CycleState& state);
// Its halves: read the state, supervise, the law, send the torques, log; then wait for the
// next state. Between them the caller may work (the next sample).
void sendCycle(const CycleParts& parts, const ReferenceSample& ref, size_t k, CycleState& state);
void finishCycle(const CycleParts& parts, CycleState& state);

// Before the program: latched faults in the handshake stay until a fault reset clears them
// after their cause is gone; with `reset` it is done (drives disabled), else the run stops
// with the reason (hil_arm::DriveFault).
void clearLatchedFaults(hil_arm::Robot& robot, bool reset);
//! The law was not ready within the wait before the program.
class LawNotReady : public hil_arm::ControlException {
 public:
  explicit LawNotReady(const std::string& message)
      : hil_arm::ControlException(message, {.kind = hil_arm::StopKind::kNotReady}) {}
};

// Before the program: drives disabled until the law is ready (a tracker-fed law's first
// sample comes after its latency plus one sample period, normally); at most 200 periods,
// else LawNotReady.
void waitUntilReady(hil_arm::Robot& robot, ControlLaw& law);

// The measurement a law sees of `state`.
inline Measurement measurementOf(const hil_arm::RobotState& state) {
  return {state.time_ns, state.q, state};
}

}  // namespace hil::ctl
