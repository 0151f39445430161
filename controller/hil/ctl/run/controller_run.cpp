#include "hil/ctl/run/controller_run.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/drive/drive_link_factory.h"
#include "hil/ctl/drive/joint_angles.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/ctl/run/run_summary.h"
#include "hil/ctl/run/stop_signal.h"
#include "hil/ctl/trajectory/reference_stream.h"
#include "hil/net/curve_keys.h"

namespace hil::ctl {
namespace {

std::atomic<bool> g_program_started{false};

// On any way out after the connection: drives off (zero volts, enable false), then the
// lease ends.
class DriveGuard {
 public:
  DriveGuard(DriveLink& link, const HandshakeInfo& hs, CycleState& state)
      : link_(link), hs_(hs), state_(state) {}
  ~DriveGuard() {
    try {
      if (!released_) release();
    } catch (...) {  // unwinding already: the drive interface's watchdog is the last line
    }
  }
  void release() {
    if (released_) return;
    sendDisabled(link_, hs_, state_);
    goodbye();
  }
  void goodbye() {
    released_ = true;
    link_.goodbye();
  }

 private:
  DriveLink& link_;
  const HandshakeInfo& hs_;
  CycleState& state_;
  bool released_ = false;
};

// What the operator needs after a stop: where the arm was and what was last commanded.
std::string lastStates(const DriveFeedbackFrame& fb, const DriveCommandFrame& cmd,
                       const HandshakeInfo& hs) {
  const int n = static_cast<int>(hs.joints.size());
  std::ostringstream s;
  s.precision(6);
  s << "  last feedback: sequence " << fb.sequence << " at "
    << static_cast<double>(fb.emulator_time_ns) * 1e-9 << " s, fault word " << fb.fault_word
    << "\n  joint angles (encoders, rad):";
  const JointVector q = jointAngles(fb, hs);
  for (int i = 0; i < n; ++i) s << ' ' << q(i);
  s << "\n  status:";
  for (int i = 0; i < n; ++i) s << ' ' << fb.status[static_cast<size_t>(i)];
  s << "\n  last command: sequence " << cmd.sequence
    << (cmd.interface == CommandInterface::kDigitalTorque ? ", torque per mille:" : ", volts:");
  for (int i = 0; i < n; ++i) s << ' ' << cmd.setpoint(static_cast<size_t>(i));
  s << '\n';
  return s.str();
}

struct Run {
  const ControllerConfig& cfg;
  const PathProgram& program;
  const RunOptions& opt;
  DriveLink& link;
};

int runConnected(const Run& r, const HandshakeInfo& hs, std::chrono::milliseconds timeout);

}  // namespace

namespace {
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
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown-host");
  return "hil-controller@" + std::string(host) + ":" + std::to_string(getpid());
}

int runController(const RunOptions& opt) {
  LawOverrides overrides;
  overrides.dpf_tau_s = opt.dpf_tau_s;
  overrides.tracker_calibration = opt.tracker_calibration;
  const ControllerConfig cfg = loadControllerConfig(opt.config_path, overrides);
  const PathProgram program = loadProgram(opt.program_path);
  preflightProgram(program, cfg.robot);  // before the Hello: a refusal holds no lease
  zmq::context_t ctx(1);
  // ZeroMQ, or the co-located fast path for shm:// (same protocol, lease and watchdog).
  const std::unique_ptr<DriveLink> owned =
      makeDriveLink(ctx, opt.drive_endpoint, net::curveClient(opt.curve_key, opt.server_key));
  DriveLink& link = *owned;
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(cfg.feedback_timeout_s * 1e3));
  const HandshakeInfo hs =
      link.connect(opt.name.empty() ? defaultControllerName() : opt.name, timeout);
  printServer(hs);
  return runConnected({cfg, program, opt, link}, hs, timeout);
}

namespace {

// The program's cycles, the log streamed as they go, and the plan's samples: each the
// cycle before it is needed, while the drive interface works on the command just sent
// (the IK is off the path from feedback to command). Returns false when a stop signal
// came before the last one.
bool runCycles(const CycleParts& parts, const Plan& plan, WindowClock& clock, CycleState& s) {
  ReferenceStream stream(plan);
  std::array<ReferenceSample, 2> refs;
  bool more = stream.next(refs[0]);
  for (size_t k = 0; more; ++k) {
    if (stopSignal() != 0) return false;
    clock.passed(k, s.feedback.emulator_time_ns);
    sendCycle(parts, refs[k % 2], k, s);
    more = stream.next(refs[(k + 1) % 2]);
    finishCycle(parts, s);
  }
  return true;
}

// After a stop or a failure in the cycles: drives off first, then the reason and the
// last states, the log so far. Returns normally only when a stop signal was the cause
// (a wait it interrupted fails with EINTR): the run then ends as a complete one does.
void stopCycles(const std::exception& e, DriveGuard& guard, CycleLog& log, const CycleState& s,
                const HandshakeInfo& hs) {
  guard.release();  // drives off before anything else
  if (stopSignal() != 0) return;
  std::fprintf(stderr, "hil-controller: drives disabled: %s\n%s", e.what(),
               lastStates(s.feedback, s.command, hs).c_str());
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

void printEnd(const CycleLog& log, const Plan& plan, const RunFigures& figures, bool complete) {
  if (!complete) {
    const int sig = stopSignal();
    std::fprintf(stderr,
                 "hil-controller: stopped by %s after %zu of %zu cycles: drives disabled, lease "
                 "released%s%s\n",
                 log.failed()     ? "a log that could not be written"
                 : sig == SIGINT  ? "SIGINT"
                 : sig == SIGTERM ? "SIGTERM"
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

// After the cycles, complete or stopped: drives off, the lease ended, the outputs written.
// The exit code: 0, 128 + a stop signal, or kExitOutputLost.
int endRun(const Run& r, const HandshakeInfo& hs, const Plan& plan, bool complete, CycleState& s,
           DriveGuard& guard, CycleLog& log, const WindowClock& clock, const RunFigures& figures,
           std::chrono::milliseconds timeout) {
  if (complete) {
    sendDisabled(r.link, hs, s);
    WireError ignored;
    (void)r.link.receive(s.feedback, ignored, timeout);
    guard.goodbye();
  } else {
    guard.release();  // a stop signal or a failed log: drives off and Goodbye
  }
  const bool log_failed = log.failed();
  const bool written = writeOutputs(log, r.opt, summaryJson(plan, log, clock, figures));
  printEnd(log, plan, figures, complete);
  if (log_failed || !written) return kExitOutputLost;
  return complete ? 0 : stopExitCode(stopSignal());
}

int runConnected(const Run& r, const HandshakeInfo& hs, std::chrono::milliseconds timeout) {
  const int n = static_cast<int>(r.cfg.robot.dof());
  CycleState s;
  DriveGuard guard(r.link, hs, s);
  if (static_cast<int>(hs.joints.size()) != n) {
    throw std::runtime_error("the drive reports " + std::to_string(hs.joints.size()) +
                             " joints, the controller's robot has " + std::to_string(n));
  }
  const double T = static_cast<double>(hs.control_period_ns) * 1e-9;
  const RigidBodyModel model(r.cfg.robot, r.cfg.gravity);
  const std::unique_ptr<InverseKinematics> kinematics = r.cfg.kinematics(model);
  const std::unique_ptr<ControlLaw> law = r.cfg.law({hs, model, *kinematics, T});
  receiveOrThrow(r.link, s.feedback, timeout, 0);  // the first frame follows the handshake
  clearLatchedFaults(r.link, hs, r.opt.fault_reset, s, timeout);
  waitUntilReady(r.link, *law, hs, s, timeout);
  const JointVector q0 = jointAngles(s.feedback, hs);
  const Measurement m0{s.feedback.emulator_time_ns, q0, s.feedback};
  const Plan plan =
      planProgram(r.program, *kinematics, law->linkAngles(m0), r.cfg.profiler_samples, T);
  printStart(plan, T);
  law->prepare(plan);
  law->reset(m0);
  Supervisor supervisor(r.cfg.max_joint_speed_rad_s, r.cfg.max_following_error_rad, T);
  supervisor.start(m0);
  const DriveScaling scaling(hs);
  CycleLog log(hs, 0, law->signals(), r.opt.log_csv, r.opt.log_limits);
  WindowClock clock(plan.windows);
  s.command.joint_count = n;
  s.command.enable = true;
  s.torque_applied = JointVector::Zero(n);
  const CycleParts parts{r.link, *law, supervisor, scaling, log, hs, timeout};
  bool complete = false;
  try {
    complete = runCycles(parts, plan, clock, s);
  } catch (const LogWriteFailed& e) {
    guard.release();  // drives off before anything else
    std::fprintf(stderr, "hil-controller: drives disabled: %s\n", e.what());
  } catch (const std::exception& e) {
    stopCycles(e, guard, log, s, hs);
  } catch (...) {
    guard.release();  // whatever it was: drives off first
    throw;
  }
  const RunFigures figures{s.saturated, law->report(), supervisor.lag()};
  return endRun(r, hs, plan, complete, s, guard, log, clock, figures, timeout);
}

}  // namespace
}  // namespace hil::ctl
