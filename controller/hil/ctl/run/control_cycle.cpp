#include "hil/ctl/run/control_cycle.h"

#include <cstdio>
#include <string>

#include "hil/sdk/fault_text.h"

namespace hil::ctl {

void sendCycle(const CycleParts& p, const ReferenceSample& ref, size_t k, CycleState& c) {
  const hil_arm::RobotState& s = p.robot.read();  // read
  const Measurement m = measurementOf(s);
  p.supervisor.checkMeasurement(m, ref);
  const JointVector& tau = p.law.update({m, ref, s.tau_applied, k});  // law
  p.robot.send(hil_arm::Torques(tau));  // write: tau_applied, saturated
  c.saturated += s.saturated ? 1 : 0;
  p.log.add(s, ref, p.robot.lastCommand());
  if (p.log.failed()) throw LogWriteFailed(p.log.failure());  // nothing recorded is lost silently
}

void finishCycle(const CycleParts& p, CycleState&) {
  const hil_arm::RobotState& s = p.robot.receive();  // the next read
  p.supervisor.observe(s, p.robot.lastCommand().sequence);
}

void runCycle(const CycleParts& p, const ReferenceSample& ref, size_t k, CycleState& c) {
  sendCycle(p, ref, k, c);
  finishCycle(p, c);
}

void clearLatchedFaults(hil_arm::Robot& robot, bool reset) {
  const uint32_t word = robot.read().fault_word;
  if (word == 0) return;
  if (!reset) {
    throw hil_arm::DriveFault(
        "the drive interface has latched faults: " + sdk::faultWordText(word) + "; " +
            sdk::howToClear(word, robot.info().server_kind) + " (run again with --fault-reset)",
        word);
  }
  robot.resetFaults();
  std::fprintf(stderr, "hil-controller: latched %s cleared by a fault reset\n",
               sdk::faultWordText(word).c_str());
}

void waitUntilReady(hil_arm::Robot& robot, ControlLaw& law) {
  constexpr int kMaxWait = 200;
  for (int waited = 0;; ++waited) {
    if (law.ready(measurementOf(robot.read()))) return;
    if (waited == kMaxWait) {
      throw LawNotReady("the law is not ready within " + std::to_string(kMaxWait) +
                        " periods (is its tracker tracked, and the calibration right?)");
    }
    (void)robot.stepDisabled();
  }
}

}  // namespace hil::ctl
