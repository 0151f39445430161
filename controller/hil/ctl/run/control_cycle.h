#pragma once
// The cyclic part of a run: for every planned sample, read the feedback, supervise, ask
// the law, write the command, log (libfranka's ControlLoop with the law as a callback).
// Any stop throws; the caller disables the drives before anything else.
#include <chrono>
#include <cstdint>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/drive/drive_link.h"
#include "hil/ctl/run/cycle_log.h"
#include "hil/ctl/run/drive_scaling.h"
#include "hil/ctl/run/supervisor.h"

namespace hil::ctl {

struct CycleParts {
  DriveLink& link;
  ControlLaw& law;
  Supervisor& supervisor;
  const DriveScaling& scaling;
  CycleLog& log;
  const HandshakeInfo& drive;
  std::chrono::milliseconds timeout;
};

// What the cycle carries from one period to the next.
struct CycleState {
  DriveFeedbackFrame feedback;  // the newest frame
  DriveCommandFrame command;    // the last one sent
  JointVector torque_applied;   // what the drives took for it (joint side, N m)
  uint64_t sequence = 0;
  uint64_t saturated = 0;  // cycles with a command clipped at the drives' limit
};

// One cycle for reference sample `ref` (the k-th of the plan): sendCycle, finishCycle.
void runCycle(const CycleParts& parts, const ReferenceSample& ref, size_t k, CycleState& state);
// Its halves: read the feedback, supervise, the law, log, send the command; then wait for
// the next feedback and check it. Between them the caller may work (the next sample).
void sendCycle(const CycleParts& parts, const ReferenceSample& ref, size_t k, CycleState& state);
void finishCycle(const CycleParts& parts, CycleState& state);

// Before the program: latched faults in the handshake stay until a command with
// fault_reset clears them after their cause is gone; with `reset`, such commands are
// sent (drives disabled), else the run stops with the reason.
void clearLatchedFaults(DriveLink& link, const HandshakeInfo& hs, bool reset, CycleState& state,
                        std::chrono::milliseconds timeout);
// Before the program: drives disabled until the law is ready (a tracker-fed law's first
// sample comes after its latency plus one sample period, normally); at most 200 periods.
void waitUntilReady(DriveLink& link, ControlLaw& law, const HandshakeInfo& hs, CycleState& state,
                    std::chrono::milliseconds timeout);
// A command with the drives disabled (zero volts), with the next sequence number.
void sendDisabled(DriveLink& link, const HandshakeInfo& hs, CycleState& state);

// Waits for the next feedback; throws with the reason if none comes or it is an error.
void receiveOrThrow(DriveLink& link, DriveFeedbackFrame& fb, std::chrono::milliseconds timeout,
                    uint64_t after_sequence);

}  // namespace hil::ctl
