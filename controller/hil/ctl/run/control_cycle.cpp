#include "hil/ctl/run/control_cycle.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "hil/ctl/drive/joint_angles.h"

namespace hil::ctl {

void sendCycle(const CycleParts& p, const ReferenceSample& ref, size_t k, CycleState& s) {
  const JointVector q_motor = jointAngles(s.feedback, p.drive);  // read
  const Measurement m{s.feedback.emulator_time_ns, q_motor, s.feedback};
  p.supervisor.checkMeasurement(m, ref);
  const JointVector& tau = p.law.update({m, ref, s.torque_applied, k});  // law
  s.saturated += p.scaling.toCommand(tau, s.command, s.torque_applied) ? 1 : 0;
  s.command.sequence = ++s.sequence;
  s.command.controller_time_ns = static_cast<int64_t>(k) * p.drive.control_period_ns;
  p.log.add(s.feedback, ref, q_motor, s.command, s.torque_applied);
  if (p.log.failed()) throw LogWriteFailed(p.log.failure());  // nothing recorded is lost silently
  if (!p.link.send(s.command)) throw std::runtime_error("drive endpoint does not accept commands");
}

void finishCycle(const CycleParts& p, CycleState& s) {
  receiveOrThrow(p.link, s.feedback, p.timeout, s.sequence);  // the next read
  p.supervisor.checkFeedback(s.feedback, s.sequence);
}

void runCycle(const CycleParts& p, const ReferenceSample& ref, size_t k, CycleState& s) {
  sendCycle(p, ref, k, s);
  finishCycle(p, s);
}

void clearLatchedFaults(DriveLink& link, const HandshakeInfo& hs, bool reset, CycleState& s,
                        std::chrono::milliseconds timeout) {
  if (hs.fault_word == 0) return;
  if (!reset) {
    throw std::runtime_error(
        "the drive interface has latched faults: " + faultWordText(hs.fault_word) + "; " +
        howToClear(hs.fault_word) + " (run again with --fault-reset)");
  }
  DriveCommandFrame c;
  c.joint_count = static_cast<int>(hs.joints.size());
  c.interface = hs.command_interface;  // a digital drive refuses volts, even zero ones
  c.fault_reset = true;                // the drives stay disabled: enable comes with the program
  for (int k = 0; k < 100 && s.feedback.fault_word != 0; ++k) {
    c.sequence = ++s.sequence;
    if (!link.send(c)) throw std::runtime_error("drive endpoint does not accept commands");
    receiveOrThrow(link, s.feedback, timeout, s.sequence);
  }
  if (s.feedback.fault_word != 0) {
    throw std::runtime_error(
        "fault reset refused: " + faultWordText(s.feedback.fault_word) +
        " is still latched (its cause persists; " +
        (s.feedback.fault_word & fault_bit::kEstop ? "an e-stop stays until released: " : "") +
        "`hilctl reset` starts the testbed anew without latches)");
  }
  std::fprintf(stderr, "hil-controller: latched %s cleared by a fault reset\n",
               faultWordText(hs.fault_word).c_str());
}

void sendDisabled(DriveLink& link, const HandshakeInfo& hs, CycleState& s) {
  DriveCommandFrame off;
  off.sequence = ++s.sequence;
  off.joint_count = static_cast<int>(hs.joints.size());
  off.interface = hs.command_interface;  // a digital drive refuses volts, even zero ones
  (void)link.send(off);
}

void waitUntilReady(DriveLink& link, ControlLaw& law, const HandshakeInfo& hs, CycleState& s,
                    std::chrono::milliseconds timeout) {
  constexpr int kMaxWait = 200;
  for (int waited = 0;; ++waited) {
    const JointVector q = jointAngles(s.feedback, hs);
    if (law.ready({s.feedback.emulator_time_ns, q, s.feedback})) return;
    if (waited == kMaxWait) {
      throw std::runtime_error("the law is not ready within " + std::to_string(kMaxWait) +
                               " periods (is its tracker tracked, and the calibration right?)");
    }
    sendDisabled(link, hs, s);
    receiveOrThrow(link, s.feedback, timeout, s.sequence);
  }
}

void receiveOrThrow(DriveLink& link, DriveFeedbackFrame& fb, std::chrono::milliseconds timeout,
                    uint64_t after) {
  WireError err;
  switch (link.receive(fb, err, timeout)) {
    case ReceiveStatus::kFeedback:
      return;
    case ReceiveStatus::kTimeout:
      throw std::runtime_error("feedback lost: nothing for " + std::to_string(timeout.count()) +
                               " ms after command " + std::to_string(after));
    case ReceiveStatus::kError:
      throw std::runtime_error(std::string("drive error (") + toString(err.code) +
                               ") after command " + std::to_string(after) + ": " + err.message);
  }
}

}  // namespace hil::ctl
