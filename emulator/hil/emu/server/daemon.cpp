#include "hil/emu/server/daemon.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <memory>

#include "hil/drive/drive_channel.h"
#include "hil/drive/event_log.h"
#include "hil/drive/loop_clock.h"
#include "hil/emu/server/daemon_stats.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/emu/server/session_service.h"
#include "hil/faults/fault_schedule_file.h"
#include "hil/net/ipc_socket_files.h"
#include "hil/net/server_access.h"
#include "hil/net/socket_factory.h"
#include "hil/net/zap_handler.h"
#include "hil/session/session_channel.h"

namespace hil::emu {
namespace {

using drive::monotonicNs;
using drive::sleepUntil;
using session::SessionChannel;

// The test seam of DaemonOptions::record_fail_after_bytes: a disk that fills up.
uint64_t& failingWriteBudget() {
  static uint64_t budget = 0;
  return budget;
}

ssize_t failingWrite(int fd, const void* data, size_t size) {
  uint64_t& budget = failingWriteBudget();
  if (budget == 0) {
    errno = ENOSPC;
    return -1;
  }
  const size_t n = static_cast<size_t>(std::min<uint64_t>(size, budget));
  const ssize_t written = ::write(fd, data, n);
  if (written > 0) budget -= static_cast<uint64_t>(written);
  return written;
}

void raisePriority() {
  (void)drive::raiseLoopPriority("hil-emulator");
}

// What a scenario consists of while it is served: the core and the channels bound to it.
struct Scenario {
  std::unique_ptr<EmulatorCore> core;
  std::unique_ptr<Telemetry> telemetry;
  std::unique_ptr<drive::DriveChannel> drive;
  std::string config_path;
};

Scenario serveScenario(zmq::context_t& ctx, const EmulatorConfig& config,
                       const std::string& config_path, const DaemonOptions& opt,
                       const net::Security& security) {
  Scenario s;
  s.config_path = config_path;
  s.core = std::make_unique<EmulatorCore>(config);
  s.telemetry = std::make_unique<Telemetry>(ctx, opt.telemetry_endpoint, *s.core, config_path,
                                            config.watchdog_periods, opt.telemetry_batch, security);
  s.drive = std::make_unique<drive::DriveChannel>(ctx, opt.drive_endpoint, *s.core, security);
  s.drive->server.setObserver(s.telemetry.get());
  if (opt.record_fail_after_bytes > 0) {
    failingWriteBudget() = opt.record_fail_after_bytes;
    s.telemetry->recorder().setWriteFn(failingWrite);
  }
  // Block on the drive channel in lockstep (a poll over both costs more system calls per
  // cycle); session requests are then served between drive messages, or within 10 ms
  // when no controller runs.
  s.drive->setReceiveTimeout(std::chrono::milliseconds(10));
  std::fprintf(stderr, "hil-emulator: %s (%s), %d joints, %s, drive %s, telemetry %s\n",
               config.plant.robot.name.c_str(), config_path.c_str(), s.core->dof(),
               config.timing_mode == TimingMode::kLockstep ? "lockstep" : "realtime",
               opt.drive_endpoint.c_str(),
               opt.telemetry_endpoint.empty() ? "off" : opt.telemetry_endpoint.c_str());
  return s;
}

// Lockstep: waits up to 10 ms for the next drive message (the fast path, a blocking
// receive, while a controller holds the lease) or, without one, for a drive message or
// a session request, whichever comes first. Returns the drive messages handled.
size_t waitLockstep(drive::DriveChannel& drive, const SessionChannel& session) {
  try {
    if (drive.server.connected()) return drive.server.drain(true);
    zmq::pollitem_t items[] = {drive.pollItem(), {nullptr, session.wakeFd(), ZMQ_POLLIN, 0}};
    zmq::poll(items, 2, std::chrono::milliseconds(10));
    return drive.server.drain(false);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    return 0;
  }
}

}  // namespace

void checkAccessControl(const DaemonOptions& opt) {
  net::checkServerAccess({opt.curve_key_path, opt.allow_path},
                         {opt.drive_endpoint, opt.session_endpoint, opt.telemetry_endpoint});
}

EmulatorConfig applyOverrides(EmulatorConfig config, const DaemonOptions& opt) {
  if (opt.timing_override) config.timing_mode = *opt.timing_override;
  if (opt.watchdog_override > 0) config.watchdog_periods = opt.watchdog_override;
  if (opt.substeps_override > 0) {
    config.plant.substeps_per_period = opt.substeps_override;
    config.plant.substep =
        static_cast<double>(config.plant.period_ns) * 1e-9 / opt.substeps_override;
  }
  if (!opt.faults_path.empty()) config.faults = loadFaultSchedule(opt.faults_path);
  return config;
}

namespace {

// The daemon while it serves: access control, the scenario (core, drive channel,
// telemetry), the session channel, and the clock loop of the scenario's timing mode.
class Daemon {
 public:
  Daemon(const EmulatorConfig& config, const DaemonOptions& opt, std::atomic<bool>& stop)
      : opt_(opt), stop_(stop), security_(accessControl()) {
    scenario_ = serveScenario(ctx_, config, opt.config_path, opt, security_);
    if (!opt.record_path.empty()) {
      scenario_.telemetry->startRecording(opt.record_path, opt.record_limits);
    }
    session_ = std::make_unique<SessionChannel>(ctx_, opt.session_endpoint, security_);
    files_.bound(opt.session_endpoint);
    noteScenarioFiles();
    service_ = std::make_unique<SessionService>(*scenario_.core, *scenario_.drive, stats_,
                                                *scenario_.telemetry, session_->counters());
    service_->setEventLog(&events_);
    scenario_.drive->server.setEventLog(&events_);
    service_->setScenarioLoader([this](const std::string& path) { loadScenario(path); });
    if (zap_) zap_->watch(session_->socket(), "session");
    watchScenario();
    session_->start(*service_);  // after the monitors: the socket is the session thread's from here
    std::fprintf(stderr, "hil-emulator: session %s\n", opt.session_endpoint.c_str());
  }

  int run() {
    while (!stop_.load(std::memory_order_relaxed)) {
      reloaded_ = false;
      if (scenario_.core->config().timing_mode == TimingMode::kLockstep) {
        runLockstep();
      } else {
        runRealtime();
      }
    }
    return shutDown();
  }

 private:
  // CURVE with an allow-list, or open on loopback only.
  net::Security accessControl() {
    net::ServerAccess access = net::makeServerAccess(ctx_, {opt_.curve_key_path, opt_.allow_path},
                                                     stats_.auth_refused, "hil-emulator");
    zap_ = std::move(access.zap);
    return access.security;
  }

  // The socket files the scenario's endpoints now have: the ones to remove at exit.
  void noteScenarioFiles() {
    files_.bound(opt_.drive_endpoint);
    files_.bound(opt_.telemetry_endpoint);
  }

  // Clients that fail the handshake before ZAP (no CURVE at all) are counted too.
  void watchScenario() {
    if (!zap_) return;
    if (zmq::socket_t* drive = scenario_.drive->zmqSocket()) zap_->watch(*drive, "drive");
    if (scenario_.telemetry->socket()) zap_->watch(*scenario_.telemetry->socket(), "telemetry");
  }

  // A new scenario: checked completely before anything of the old one is let go, so that
  // a broken config leaves the daemon serving the old one. Only without a controller.
  void loadScenario(const std::string& path) {
    if (scenario_.drive->server.connected()) {
      throw ScenarioRefused(ErrorCode::kLeaseHeld,
                            "controller '" + scenario_.drive->server.controllerName() +
                                "' holds the drive channel; a scenario loads only without one");
    }
    EmulatorConfig next;
    try {
      next = applyOverrides(loadEmulatorConfig(path), opt_);
      EmulatorCore trial(next);  // a trial build: throws for what the plant cannot step
    } catch (const std::exception& e) {
      throw ScenarioRefused(ErrorCode::kInvalidArgument, e.what());
    }
    scenario_.telemetry->flush();
    scenario_.telemetry->stopRecording();
    scenario_.drive.reset();  // unbinds the endpoints before the new scenario binds them
    scenario_.telemetry.reset();
    scenario_ = serveScenario(ctx_, next, path, opt_, security_);
    service_->rebind(*scenario_.core, *scenario_.drive, *scenario_.telemetry);
    scenario_.drive->server.setEventLog(&events_);
    fault_word_ = scenario_.core->faultWord();
    events_.post(EventKind::kScenario, 0, "loaded " + path);
    watchScenario();
    noteScenarioFiles();
    reloaded_ = true;
  }

  void runLockstep() {
    while (!stop_.load(std::memory_order_relaxed) && !reloaded_) {
      const size_t handled = waitLockstep(*scenario_.drive, *session_);
      // At most one session request between two periods: a client costs the controller
      // one request's share of the loop (a memcpy of a ground-truth page at most).
      session_->serveWaiting();
      // 10 ms without a command: hold nothing back.
      if (handled == 0 && !reloaded_) scenario_.telemetry->flush();
      logEvents();
    }
  }

  void runRealtime() {
    if (opt_.realtime_priority) raisePriority();
    const int64_t period = scenario_.core->config().plant.period_ns;
    int64_t deadline = monotonicNs() + period;
    while (!stop_.load(std::memory_order_relaxed) && !reloaded_) {
      sleepUntil(deadline);
      const int64_t now = monotonicNs();
      if (now >= deadline + period) ++stats_.late_periods;
      scenario_.drive->server.drain();
      scenario_.core->advance();
      scenario_.drive->server.publishFeedback();
      scenario_.telemetry->onPeriod();
      // Session requests in what is left of the period, never past 60 % of it: the next
      // deadline belongs to the drives.
      const int64_t slack_end = deadline + period * 6 / 10;
      while (!reloaded_ && monotonicNs() < slack_end && session_->serveWaiting()) {
      }
      logEvents();
      deadline += period;
      // After a long stall, start the clock again rather than run a burst of periods.
      if (now > deadline + 100 * period) deadline = now + period;
    }
  }

  // After the cycle: a change of the fault word is an event; the events posted are
  // printed (the loop only copied them into the log's ring).
  void logEvents() {
    Recorder& rec = scenario_.telemetry->recorder();
    if (rec.takeStopped()) {
      events_.post(EventKind::kRecording, scenario_.core->state().step, rec.stopReason());
    }
    const uint32_t word = scenario_.core->faultWord();
    if (word != fault_word_) {
      const EventKind kind =
          (word & ~fault_word_) != 0 ? EventKind::kFaultLatched : EventKind::kFaultReset;
      events_.post(kind, scenario_.core->state().step, {}, word);
      fault_word_ = word;
    }
    events_.flush(stderr, monotonicNs());
  }

  int shutDown() {
    events_.flush(stderr, monotonicNs());
    scenario_.telemetry->flush();
    scenario_.telemetry->stopRecording();  // SIGTERM: everything recorded is on disk
    const uint64_t steps = scenario_.core->state().step;
    session_.reset();  // its thread first: it may still hand a request to the loop
    scenario_.drive.reset();
    scenario_.telemetry.reset();
    files_.removeOwn();  // only the files this daemon created, if still there
    std::fprintf(stderr, "hil-emulator: stopped after %llu steps\n",
                 static_cast<unsigned long long>(steps));
    return 0;
  }

  zmq::context_t ctx_{1};
  const DaemonOptions& opt_;
  std::atomic<bool>& stop_;
  DaemonStats stats_;
  EventLog events_;  // before the scenario and the service, which post to it
  std::unique_ptr<net::ZapHandler> zap_;
  net::Security security_;
  Scenario scenario_;
  std::unique_ptr<SessionChannel> session_;
  std::unique_ptr<SessionService> service_;
  net::IpcSocketFiles files_;
  bool reloaded_ = false;
  uint32_t fault_word_ = 0;
};

}  // namespace

int runDaemon(const EmulatorConfig& config, const DaemonOptions& opt, std::atomic<bool>& stop) {
  // Every endpoint checked before any is bound: one in use is refused with its holder.
  net::IpcSocketFiles::claim({opt.drive_endpoint, opt.session_endpoint, opt.telemetry_endpoint});
  Daemon daemon(config, opt, stop);
  return daemon.run();
}

}  // namespace hil::emu
