#include "server/daemon.h"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cstdio>
#include <filesystem>

#include "hil/net/socket_factory.h"
#include "server/daemon_stats.h"
#include "server/drive_channel.h"
#include "server/emulator_core.h"
#include "server/session_channel.h"

namespace hil::emu {
namespace {

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

void sleepUntil(int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = t_ns / 1'000'000'000;
  ts.tv_nsec = t_ns % 1'000'000'000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void raisePriority() {
  sched_param p{};
  p.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    std::fprintf(stderr, "hil-emulator: SCHED_FIFO not available, running at normal priority\n");
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "hil-emulator: mlockall failed, pages may fault in the loop\n");
  }
}

// A stale socket file from a killed daemon would make bind fail; a live daemon on the
// same path is detected by the session status probe in main before we get here.
void removeStaleIpc(const std::string& endpoint) {
  const std::string path = net::ipcPath(endpoint);
  if (!path.empty()) std::filesystem::remove(path);
}

}  // namespace

int runDaemon(const EmulatorConfig& config, const DaemonOptions& opt, std::atomic<bool>& stop) {
  EmulatorCore core(config);
  zmq::context_t ctx(1);
  removeStaleIpc(opt.drive_endpoint);
  removeStaleIpc(opt.session_endpoint);
  removeStaleIpc(opt.telemetry_endpoint);
  DaemonStats stats;
  Telemetry telemetry(ctx, opt.telemetry_endpoint, core, opt.config_path, config.watchdog_periods,
                      opt.telemetry_batch);
  if (!opt.record_path.empty()) telemetry.startRecording(opt.record_path);
  DriveChannel drive(ctx, opt.drive_endpoint, core, telemetry);
  SessionChannel session(ctx, opt.session_endpoint, core, drive, stats, telemetry);
  std::fprintf(stderr, "hil-emulator: %s, %d joints, %s, drive %s, session %s, telemetry %s\n",
               config.plant.robot.name.c_str(), core.dof(),
               config.timing_mode == TimingMode::kLockstep ? "lockstep" : "realtime",
               opt.drive_endpoint.c_str(), opt.session_endpoint.c_str(),
               opt.telemetry_endpoint.empty() ? "off" : opt.telemetry_endpoint.c_str());

  if (config.timing_mode == TimingMode::kLockstep) {
    // Block on the drive socket (a poll over both sockets costs more system calls per
    // cycle); session requests are served between drive messages, or within 10 ms when
    // no controller runs.
    drive.socket().set(zmq::sockopt::rcvtimeo, 10);
    while (!stop.load(std::memory_order_relaxed)) {
      size_t handled = 0;
      try {
        handled = drive.drain(true);
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
      session.drain();
      if (handled == 0) telemetry.flush();  // 10 ms without a command: hold nothing back
    }
  } else {
    if (opt.realtime_priority) raisePriority();
    const int64_t period = config.control_period_ns;
    int64_t deadline = monotonicNs() + period;
    while (!stop.load(std::memory_order_relaxed)) {
      sleepUntil(deadline);
      const int64_t now = monotonicNs();
      if (now >= deadline + period) ++stats.late_periods;
      drive.drain();
      session.drain();
      core.advance();
      drive.publishFeedback();
      telemetry.onPeriod();
      deadline += period;
      // After a long stall, start the clock again rather than run a burst of periods.
      if (now > deadline + 100 * period) deadline = now + period;
    }
  }
  telemetry.flush();
  telemetry.stopRecording();  // SIGTERM: everything recorded is on disk
  removeStaleIpc(opt.drive_endpoint);
  removeStaleIpc(opt.session_endpoint);
  removeStaleIpc(opt.telemetry_endpoint);
  std::fprintf(stderr, "hil-emulator: stopped after %llu steps\n",
               static_cast<unsigned long long>(core.state().step));
  return 0;
}

}  // namespace hil::emu
