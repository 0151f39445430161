#include "hil/ctl/run/controller_run.h"

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/ctl/run/run_summary.h"
#include "hil/ctl/trajectory/reference_stream.h"
#include "hil/drive/loop_clock.h"
#include "hil/sdk/robot_impl.h"
#include "hil_arm/robot.h"
#include "hil_arm/stop_signals.h"

namespace hil::ctl {
namespace {

std::atomic<bool> g_program_started{false};

// What the operator needs after a stop: where the arm was and what was last commanded.
std::string lastStates(const hil_arm::RobotState& st, const hil_arm::Command& cmd) {
  std::ostringstream s;
  s.precision(6);
  s << "  last feedback: sequence " << st.sequence << " at "
    << static_cast<double>(st.time_ns) * 1e-9 << " s, fault word " << st.fault_word
    << "\n  joint angles (encoders, rad):";
  for (int i = 0; i < st.dof(); ++i) s << ' ' << st.q(i);
  s << "\n  status:";
  for (int i = 0; i < st.dof(); ++i) s << ' ' << st.status[static_cast<size_t>(i)];
  s << "\n  last command: sequence " << cmd.sequence
    << (cmd.interface == CommandInterface::kDigitalTorque ? ", torque per mille:" : ", volts:");
  for (int i = 0; i < cmd.joint_count; ++i) s << ' ' << cmd.setpoint[static_cast<size_t>(i)];
  s << '\n';
  return s.str();
}

struct Run {
  const ControllerConfig& cfg;
  const PathProgram& program;
  const RunOptions& opt;
  hil_arm::Robot& robot;
};

int runConnected(const Run& r);

// What the controller talks to: it runs the same against either, the line is for the
// operator (and the log it goes into).
void printServer(const HandshakeInfo& hs) {
  const char* kind = hs.server_kind == ServerKind::kBridge     ? "hil-bridge"
                     : hs.server_kind == ServerKind::kEmulator ? "hil-emulator"
                                                               : "a drive server";
  std::string sensors;
  for (const SensorInfo& s : hs.sensors) sensors += (sensors.empty() ? "" : ", ") + s.name;
  std::fprintf(stderr, "hil-controller: drives of %s by %s%s%s, %zu joints, sensors: %s\n",
               hs.robot_name.c_str(), kind, hs.drive_interface.empty() ? "" : ": ",
               hs.drive_interface.c_str(), hs.joints.size(),
               sensors.empty() ? "encoders only" : sensors.c_str());
}

}  // namespace

bool programStarted() {
  return g_program_started.load();
}

std::string defaultControllerName() {
  return sdk::defaultClientName("hil-controller");
}

int runController(const RunOptions& opt) {
  const ControllerConfig cfg = loadControllerConfig(opt.config_path, opt.config_settings);
  const PathProgram program = loadProgram(opt.program_path);
  preflightProgram(program, cfg.robot);  // before the Hello: a refusal holds no lease
  // A realtime drive interface's watchdog counts this side's late commands: a loaded
  // machine needs the controller above the load too (a warning each when not allowed).
  if (opt.realtime_priority) (void)drive::raiseLoopPriority("hil-controller");
  hil_arm::ConnectOptions connect;
  connect.name = opt.name.empty() ? defaultControllerName() : opt.name;
  connect.timeout = std::chrono::milliseconds(static_cast<int64_t>(cfg.feedback_timeout_s * 1e3));
  connect.curve_key_file = opt.curve_key;
  connect.server_key_file = opt.server_key;
  // ZeroMQ, or the co-located fast path for shm:// (same protocol, lease and watchdog).
  hil_arm::Robot robot(opt.drive_endpoint, connect);
  printServer(robot.info());
  return runConnected({cfg, program, opt, robot});
}

namespace {

// How the cycles ended: no stop when the last one ran.
using RunEnd = std::optional<hil_arm::StopReason>;

hil_arm::StopReason interrupted(int signal) {
  return {.kind = hil_arm::StopKind::kInterrupted, .signal = signal};
}

// The program's cycles, the log streamed as they go, and the plan's samples: each the
// cycle before it is needed, while the drive interface works on the command just sent
// (the IK is off the path from feedback to command). Stopped (kInterrupted) when a stop
// signal came before the last one; any other stop throws.
RunEnd runCycles(const CycleParts& parts, const Plan& plan, WindowClock& clock, CycleState& s) {
  ReferenceStream stream(plan);
  std::array<ReferenceSample, 2> refs;
  bool more = stream.next(refs[0]);
  for (size_t k = 0; more; ++k) {
    if (const int sig = hil_arm::StopSignals::received(); sig != 0) return interrupted(sig);
    clock.passed(k, parts.robot.read().time_ns);
    sendCycle(parts, refs[k % 2], k, s);
    more = stream.next(refs[(k + 1) % 2]);
    finishCycle(parts, s);
  }
  return std::nullopt;
}

// The stop an exception out of the cycles is: a log that could not be written; else a
// stop signal's when one came (a wait it interrupted fails); else its own kind (the
// SDK's, the supervisor's), kOther for one that is no hil_arm::Exception.
hil_arm::StopReason reasonOf(const std::exception& e) {
  const auto* typed = dynamic_cast<const hil_arm::Exception*>(&e);
  if (typed != nullptr && typed->reason().kind == hil_arm::StopKind::kOutputLost) {
    return typed->reason();
  }
  if (const int sig = hil_arm::StopSignals::received(); sig != 0) return interrupted(sig);
  return typed != nullptr ? typed->reason() : hil_arm::StopReason{};
}

// After an exception in the cycles: drives off first, then by its kind. A stop signal
// and a log that cannot be written (said) end the run as a complete one does: their stop
// is returned. Any other prints the reason and the last states, writes the log so far
// and propagates.
hil_arm::StopReason stopCycles(const std::exception& e, hil_arm::Robot& robot, CycleLog& log) {
  robot.stop();  // drives off before anything else
  const hil_arm::StopReason stop = reasonOf(e);
  if (stop.kind == hil_arm::StopKind::kInterrupted) return stop;
  if (stop.kind == hil_arm::StopKind::kOutputLost) {
    std::fprintf(stderr, "hil-controller: drives disabled: %s\n", e.what());
    return stop;
  }
  std::fprintf(stderr, "hil-controller: drives disabled: %s\n%s", e.what(),
               lastStates(robot.read(), robot.lastCommand()).c_str());
  try {
    log.finish();  // nothing recorded is lost
  } catch (const std::exception& failed) {
    std::fprintf(stderr, "hil-controller: %s\n", failed.what());
  }
  throw;
}

// The program's length, before its first cycle: what hilctl's progress line counts against.
void printStart(const Plan& plan, double period_s) {
  g_program_started.store(true);
  std::fprintf(stderr, "hil-controller: program of %zu cycles (%.3f s)\n", plan.cycles,
               static_cast<double>(plan.cycles) * period_s);
}

void printEnd(const CycleLog& log, const Plan& plan, const RunFigures& figures,
              const RunEnd& stop) {
  if (stop) {
    const int sig = stop->signal;
    std::fprintf(stderr,
                 "hil-controller: stopped by %s after %zu of %zu cycles: drives disabled, lease "
                 "released%s%s\n",
                 stop->kind == hil_arm::StopKind::kOutputLost ? "a log that could not be written"
                 : sig == SIGINT                              ? "SIGINT"
                 : sig == SIGTERM                             ? "SIGTERM"
                                                              : "a signal",
                 log.size(), plan.cycles, log.path().empty() ? "" : ", log ", log.path().c_str());
    return;
  }
  std::fprintf(stderr,
               "hil-controller: %zu cycles, %llu saturated, feedback lag %.2f periods mean, %llu "
               "max\n",
               log.size(), static_cast<unsigned long long>(figures.saturated), figures.lag.mean(),
               static_cast<unsigned long long>(figures.lag.max));
}

// The log closed and the summary written, each failure said with its file and error (the
// summary then goes to stderr, so that it is not lost). Whether both were written.
bool writeOutputs(CycleLog& log, const RunOptions& opt, const std::string& summary) {
  bool written = true;
  try {
    log.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-controller: %s\n", e.what());
    written = false;
  }
  if (opt.summary_json.empty()) return written;
  try {
    writeSummary(opt.summary_json, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-controller: %s; the summary instead:\n%s\n", e.what(),
                 summary.c_str());
    written = false;
  }
  return written;
}

// The exit code of a run that ended: 0 complete, 128 + a stop signal, kExitOutputLost.
int exitCodeOf(const RunEnd& stop) {
  if (!stop) return 0;
  if (stop->kind == hil_arm::StopKind::kOutputLost) return kExitOutputLost;
  return hil_arm::StopSignals::exitCode(stop->signal);
}

// After the cycles, complete or stopped: drives off, the lease ended, the outputs written.
// The exit code: exitCodeOf, or kExitOutputLost when an output could not be written.
int endRun(const Run& r, const Plan& plan, const RunEnd& stop, CycleLog& log,
           const WindowClock& clock, const RunFigures& figures) {
  if (!stop) (void)r.robot.stepDisabled();  // drives off, and the period that says so
  r.robot.stop();                           // then the lease ends
  const bool written = writeOutputs(log, r.opt, summaryJson(plan, log, clock, figures));
  printEnd(log, plan, figures, stop);
  return written ? exitCodeOf(stop) : kExitOutputLost;
}

// The program planned from where the arm is, once the law is ready.
Plan preparedPlan(const Run& r, ControlLaw& law, const InverseKinematics& kinematics) {
  clearLatchedFaults(r.robot, r.opt.fault_reset);
  waitUntilReady(r.robot, law);
  const Measurement m0 = measurementOf(r.robot.read());
  Plan plan = planProgram(r.program, kinematics, law.linkAngles(m0), r.cfg.profiler_samples,
                          r.robot.info().controlPeriodS());
  printStart(plan, r.robot.info().controlPeriodS());
  law.prepare(plan);
  law.reset(m0);
  return plan;
}

int runConnected(const Run& r) {
  const HandshakeInfo& hs = r.robot.info();
  const int n = static_cast<int>(r.cfg.robot.dof());
  if (hs.dof() != n) {
    throw std::runtime_error("the drive reports " + std::to_string(hs.joints.size()) +
                             " joints, the controller's robot has " + std::to_string(n));
  }
  const double T = hs.controlPeriodS();
  const RigidBodyModel model(r.cfg.robot, r.cfg.gravity);
  const std::unique_ptr<InverseKinematics> kinematics = r.cfg.kinematics(model);
  const std::unique_ptr<ControlLaw> law = r.cfg.law({hs, model, *kinematics, T});
  const Plan plan = preparedPlan(r, *law, *kinematics);
  Supervisor supervisor(r.cfg.max_joint_speed_rad_s, r.cfg.max_following_error_rad, T);
  supervisor.start(measurementOf(r.robot.read()));
  CycleLog log(hs, 0, law->signals(), r.opt.log_csv, r.opt.log_limits);
  WindowClock clock(plan.windows);
  CycleState s;
  const CycleParts parts{r.robot, *law, supervisor, log};
  RunEnd stop;
  try {
    stop = runCycles(parts, plan, clock, s);
  } catch (const std::exception& e) {
    stop = stopCycles(e, r.robot, log);
  } catch (...) {
    r.robot.stop();  // whatever it was: drives off first
    throw;
  }
  const RunFigures figures{s.saturated, law->report(), supervisor.lag()};
  return endRun(r, plan, stop, log, clock, figures);
}

}  // namespace
}  // namespace hil::ctl
