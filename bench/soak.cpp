#include "soak.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <zmq.hpp>

#include "bench_support.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_client.h"
#include "hil/v3/session.pb.h"
#include "hil/v3/telemetry.pb.h"
#include "proc_sample.h"

namespace hil::bench {
namespace {

std::atomic<bool> g_stop{false};
void onStop(int) {
  g_stop = true;
}

constexpr int kObservers = 3, kPollers = 2;

struct Sample {
  double wall_s = 0, emulated_s = 0;
  uint64_t step = 0, late = 0;
  ProcSample daemon, controller;
  std::vector<ProcSample> clients;  // the observers, then the pollers
};

struct Phase {
  std::string timing;
  double program_s = 0;
  std::vector<Sample> samples;
  long controller_peak_kb = 0;
  int controller_runs = 0, controller_stops = 0;  // stops: a fault ended the run (exit 1)
  std::vector<std::string> observer_reports;
  DaemonStatus last;
  uint32_t parts = 0;
  std::string dir;
};

// The hold program and the fault schedule that repeats every emulated minute: a burst
// of lost commands, the tracker occluded, and every three minutes a drive fault (the
// controller stops; the next run clears it with --fault-reset).
void writeInputs(const std::string& dir, double program_s) {
  std::ofstream(dir + "/hold.yaml")
      << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
      << "    - {type: dwell, duration_s: " << program_s << ", tag: hold}\n";
  std::ofstream(dir + "/faults.yaml")
      << "seed: 7\nfaults:\n"
      << "  - {kind: channel.burst_loss, at_s: 10.0, duration_s: 5.0, period_s: 60.0, "
         "p_good_to_bad: 0.01, p_bad_to_good: 0.3, loss_good: 0.0, loss_bad: 1.0}\n"
      << "  - {kind: tracker.occlusion, at_s: 25.0, duration_s: 0.15, period_s: 60.0, "
         "tracker: 1}\n"
      << "  - {kind: drive.fault, at_s: 170.0, period_s: 180.0, joint: 2}\n";
}

ChildProcess startController(const std::string& dir, const std::string& drive, int run) {
  return ChildProcess::start(
      {executableDir() + "/hil-controller", "--drive", drive, "--config",
       kSrc + "/configs/controller/dobdpf_conventional.yaml", "--program", dir + "/hold.yaml",
       "--fault-reset", "--name", "soak-" + std::to_string(run), "--log", dir + "/controller.csv"},
      dir + "/controller.log");
}

// A sample of every process and of the daemon's clock.
Sample takeSample(session::SessionClient& s, Daemon& d, ChildProcess& ctl,
                  std::vector<ChildProcess>& clients, double wall_s) {
  Sample x;
  const DaemonStatus st = s.status();
  x.wall_s = wall_s;
  x.emulated_s = static_cast<double>(st.emulator_time_ns) * 1e-9;
  x.step = st.step;
  x.late = st.late_periods;
  x.daemon = sampleProcess(d.process.pid());
  if (ctl.pid() > 0) x.controller = sampleProcess(ctl.pid());
  for (ChildProcess& c : clients) x.clients.push_back(sampleProcess(c.pid()));
  return x;
}

std::vector<ChildProcess> startClients(const std::string& dir, const std::string& telemetry,
                                       const std::string& session) {
  std::vector<ChildProcess> c;
  const std::string self = executableDir() + "/hil-bench";
  for (int i = 0; i < kObservers; ++i) {
    c.push_back(ChildProcess::start({self, "soak-observer", "--endpoint", telemetry},
                                    dir + "/observer" + std::to_string(i) + ".out"));
  }
  for (int i = 0; i < kPollers; ++i) {
    c.push_back(ChildProcess::start({self, "soak-poller", "--endpoint", session, "--hz", "5"},
                                    dir + "/poller" + std::to_string(i) + ".out"));
  }
  return c;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The controller runs one after the other until the phase's time is up.
void driveThePhase(Phase& p, Daemon& d, std::vector<ChildProcess>& clients, double limit_s,
                   const SoakOptions& o) {
  zmq::context_t ctx(1);
  session::SessionClient s(ctx, d.session, std::chrono::milliseconds(5000));
  (void)s.reset();
  const auto t0 = Clock::now();
  ChildProcess ctl = startController(p.dir, d.drive, ++p.controller_runs);
  double next_sample = 0;
  for (;;) {
    const double wall = seconds(Clock::now() - t0);
    if (auto code = ctl.wait(std::chrono::milliseconds(100))) {
      p.controller_stops += *code != 0 ? 1 : 0;
      ctl = startController(p.dir, d.drive, ++p.controller_runs);
    }
    if (ctl.pid() > 0) {
      p.controller_peak_kb = std::max(p.controller_peak_kb, sampleProcess(ctl.pid()).hwm_kb);
    }
    if (wall < next_sample) continue;
    next_sample += o.sample_s;
    p.samples.push_back(takeSample(s, d, ctl, clients, wall));
    const Sample& x = p.samples.back();
    std::fprintf(stderr, "soak %s: %.0f s wall, %.1f min emulated, daemon %ld kB, %d fds\n",
                 p.timing.c_str(), x.wall_s, x.emulated_s / 60, x.daemon.rss_kb, x.daemon.fds);
    if ((p.timing == "lockstep" ? x.emulated_s : x.wall_s) >= limit_s) break;
  }
  (void)ctl.stop();
  p.last = s.status();
  v3::SessionRequest stop;
  stop.mutable_stop_recording();
  p.parts = s.call(stop).recording().part() + 1;
}

Phase runPhase(const std::string& timing, double limit_s, const SoakOptions& o) {
  Phase p;
  p.timing = timing;
  p.program_s = o.program_s;
  p.dir = "/tmp/hil-soak-" + std::to_string(getpid()) + "-" + timing;
  std::filesystem::create_directories(p.dir);
  writeInputs(p.dir, o.program_s);
  const std::string base = "ipc://" + p.dir + "/";
  const auto part_bytes = static_cast<uint64_t>(o.max_part_mb * 1e6);
  std::vector<std::string> extra{
      "--telemetry", base + "telemetry",     "--faults",   p.dir + "/faults.yaml",
      "--record",    p.dir + "/soak.hilrec", "--max-size", std::to_string(part_bytes),
      "--rotate",    "--keep-parts",         "2"};
  // The configured watchdog in both phases: a controller's streamed plan is checked in
  // milliseconds, so no lenient watchdog covers a planning pause any more.
  // The drive channel on the co-located fast path, as experiments use by default.
  const std::string drive = "shm://hil-soak-" + std::to_string(getpid()) + "-" + timing;
  Daemon d = startDaemon(drive, base + "session", timing, extra);
  std::vector<ChildProcess> clients = startClients(p.dir, base + "telemetry", base + "session");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the observers subscribe
  driveThePhase(p, d, clients, limit_s, o);
  for (int i = 0; i < static_cast<int>(clients.size()); ++i) {
    (void)clients[static_cast<size_t>(i)].stop();
    if (i < kObservers) {
      p.observer_reports.push_back(slurp(p.dir + "/observer" + std::to_string(i) + ".out"));
    }
  }
  (void)d.process.stop();
  return p;
}

// Least squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  const double den = n * sxx - sx * sx;
  return den == 0 ? 0 : (n * sxy - sx * sy) / den;
}

// The loop rate (periods per wall second) over the samples within [from, to] s.
double rateBetween(const std::vector<Sample>& v, double from, double to) {
  const Sample* a = nullptr;
  const Sample* b = nullptr;
  for (const Sample& x : v) {
    if (x.wall_s >= from && !a) a = &x;
    if (x.wall_s <= to) b = &x;
  }
  if (!a || !b || b->wall_s <= a->wall_s) return 0;
  return static_cast<double>(b->step - a->step) / (b->wall_s - a->wall_s);
}

std::string fmt(const char* f, auto... args) {
  char b[512];
  std::snprintf(b, sizeof b, f, args...);
  return b;
}

// min-max of a field over the samples after warm-up, as "a" or "a-b".
template <class F>
std::string range(const std::vector<Sample>& v, size_t from, F field) {
  long lo = LONG_MAX, hi = LONG_MIN;
  for (size_t i = from; i < v.size(); ++i) {
    lo = std::min(lo, field(v[i]));
    hi = std::max(hi, field(v[i]));
  }
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

std::string processRows(const Phase& p, size_t warm) {
  const auto& v = p.samples;
  std::string out = "| process | RSS kB (after warm-up) | fds | threads |\n|---|---|---|---|\n";
  out += "| hil-emulator | " + range(v, warm, [](const Sample& x) { return x.daemon.rss_kb; }) +
         " | " + range(v, warm, [](const Sample& x) { return long{x.daemon.fds}; }) + " | " +
         range(v, warm, [](const Sample& x) { return long{x.daemon.threads}; }) + " |\n";
  for (size_t c = 0; c < static_cast<size_t>(kObservers + kPollers); ++c) {
    const std::string name = c < kObservers ? "observer " + std::to_string(c + 1)
                                            : "status poller " + std::to_string(c - kObservers + 1);
    out += "| " + name + " | " +
           range(v, warm, [c](const Sample& x) { return x.clients[c].rss_kb; }) + " | " +
           range(v, warm, [c](const Sample& x) { return long{x.clients[c].fds}; }) + " | " +
           range(v, warm, [c](const Sample& x) { return long{x.clients[c].threads}; }) + " |\n";
  }
  return out;
}

// Realtime: the share of late periods in each sampling interval.
std::string lateShares(const std::vector<Sample>& v) {
  std::string out;
  for (size_t i = 1; i < v.size(); ++i) {
    const double steps = static_cast<double>(v[i].step - v[i - 1].step);
    const double late = static_cast<double>(v[i].late - v[i - 1].late);
    out += fmt("%s%.0f s: %.2f %%", i == 1 ? "" : ", ", v[i].wall_s,
               steps > 0 ? 100.0 * late / steps : 0.0);
  }
  return out;
}

std::string report(const Phase& p) {
  const auto& v = p.samples;
  if (v.size() < 3) return "(" + p.timing + ": too few samples)\n";
  const double end_s = v.back().emulated_s;
  size_t warm = 0;  // warm-up: the first tenth of the emulated time
  while (warm + 2 < v.size() && v[warm].emulated_s < 0.1 * end_s) ++warm;
  std::vector<double> h, mb;
  for (size_t i = warm; i < v.size(); ++i) {
    h.push_back(v[i].emulated_s / 3600.0);
    mb.push_back(static_cast<double>(v[i].daemon.rss_kb) / 1024.0);
  }
  const double first = rateBetween(v, 0, 60), last = rateBetween(v, v.back().wall_s - 60, 1e18);
  std::string out =
      fmt("**%s**: %.2f h emulated in %.0f s wall, %llu periods, %d controller runs (%d ended by "
          "the drive fault), %u recording parts.\n\n",
          p.timing.c_str(), end_s / 3600, v.back().wall_s,
          static_cast<unsigned long long>(v.back().step), p.controller_runs, p.controller_stops,
          p.parts);
  out +=
      fmt("- daemon RSS %ld -> %ld kB; growth after warm-up (%.1f min emulated): %.2f MB per "
          "emulated hour (target <= 1)\n",
          v.front().daemon.rss_kb, v.back().daemon.rss_kb, v[warm].emulated_s / 60, slope(h, mb));
  out +=
      fmt("- loop rate: first minute %.0f periods/s, last minute %.0f (%+.1f %%, target "
          "within 5 %%)\n",
          first, last, first > 0 ? 100.0 * (last - first) / first : 0.0);
  out += fmt("- controller peak RSS (VmHWM, any run of the %.0f s hold): %.1f MB\n", p.program_s,
             static_cast<double>(p.controller_peak_kb) / 1024);
  out +=
      fmt("- faults: %llu commands lost by the channel, fault word now 0x%x; late periods %llu\n",
          static_cast<unsigned long long>(p.last.commands_lost), p.last.fault_word,
          static_cast<unsigned long long>(p.last.late_periods));
  out += "- observers (frames, lost): ";
  for (const std::string& r : p.observer_reports) out += "`" + r.substr(0, r.find('\n')) + "` ";
  out += "\n";
  if (p.timing == "realtime") out += "- late-period share per interval: " + lateShares(v) + "\n";
  return out + "\n" + processRows(p, warm) + "\n";
}

}  // namespace

std::string soak(const SoakOptions& o) {
  forwardStopSignals();  // Ctrl-C: the daemon, controller and clients end with the soak
  std::string out =
      fmt("The drive channel over shm://; a hold program of %.0f s per controller run (then the "
          "next run), 3 telemetry observers, 2 "
          "status pollers at 5 Hz, a recording in %.0f MB parts (rotated, 2 kept), faults every "
          "emulated minute (a 5 s burst-loss window, a 150 ms tracker occlusion) and a drive "
          "fault every 3 minutes (the run stops; the next clears it with --fault-reset); samples "
          "every %.0f s.\n\n",
          o.program_s, o.max_part_mb, o.sample_s);
  if (o.lockstep_hours > 0) out += report(runPhase("lockstep", o.lockstep_hours * 3600, o));
  if (o.realtime_min > 0) out += report(runPhase("realtime", o.realtime_min * 60, o));
  return out;
}

int runSoakObserver(const std::string& endpoint) {
  std::signal(SIGTERM, onStop);
  (void)setpriority(PRIO_PROCESS, 0, 10);  // as a monitoring client on the daemon's host
  zmq::context_t ctx(1);
  zmq::socket_t sub = net::makeSocket(ctx, zmq::socket_type::sub, net::telemetryLimits());
  sub.set(zmq::sockopt::subscribe, "");
  sub.connect(endpoint);
  uint64_t frames = 0, last = 0, lost = 0;
  zmq::message_t m;
  v3::TelemetryBatch batch;
  while (!g_stop) {
    zmq::pollitem_t item{sub.handle(), 0, ZMQ_POLLIN, 0};
    try {
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) != 1) continue;
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;  // SIGTERM: the loop's condition ends it
      throw;
    }
    while (sub.recv(m, zmq::recv_flags::dontwait)) {
      if (!batch.ParseFromArray(m.data(), static_cast<int>(m.size()))) continue;
      for (const v3::PeriodRecord& r : batch.records()) {
        if (last && r.sequence() > last + 1) lost += r.sequence() - last - 1;
        last = r.sequence();
        ++frames;
      }
    }
  }
  std::printf("%llu frames, %llu lost\n", static_cast<unsigned long long>(frames),
              static_cast<unsigned long long>(lost));
  return 0;
}

int runStatusPoller(const std::string& endpoint, double hz) {
  std::signal(SIGTERM, onStop);
  zmq::context_t ctx(1);
  session::SessionClient s(ctx, endpoint, std::chrono::milliseconds(5000));
  uint64_t polls = 0, failed = 0;
  const auto period = std::chrono::duration<double>(1.0 / hz);
  while (!g_stop) {
    try {
      (void)s.status();
      ++polls;
    } catch (const std::exception&) {
      ++failed;
    }
    std::this_thread::sleep_for(period);
  }
  std::printf("%llu polls, %llu failed\n", static_cast<unsigned long long>(polls),
              static_cast<unsigned long long>(failed));
  return 0;
}

}  // namespace hil::bench
