#include "session_load.h"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>
#include <zmq.hpp>

#include "bench_support.h"
#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_client.h"
#include "hil/v3/session.pb.h"

namespace hil::bench {
namespace {

std::atomic<bool> g_stop{false};

std::string heaviestRead(uint64_t id) {
  v3::SessionRequest r;
  r.set_request_id(id);
  r.mutable_ground_truth()->set_history(true);
  r.mutable_ground_truth()->set_max_samples(1u << 30);  // a whole page, every time
  return r.SerializeAsString();
}

std::vector<ChildProcess> startClients(const std::string& session, int count, bool silent) {
  std::vector<ChildProcess> out;
  for (int i = 0; i < count; ++i) {
    std::vector<std::string> argv{executableDir() + "/hil-bench", "session-client", "--endpoint",
                                  session};
    if (silent) argv.insert(argv.end(), {"--silent", "--requests", "100"});
    out.push_back(ChildProcess::start(argv, "/tmp/hil-bench-session-client.log"));
  }
  return out;
}

void stopAll(std::vector<ChildProcess>& clients) {
  for (auto& c : clients) c.stop();
  clients.clear();
}

// The first page of ground truth exists before the load starts.
void fillHistory(const std::string& drive) {
  (void)closedLoop(drive, 3000, false);
}

struct Phase {
  Percentiles rtt_us;
  double late_share = 0.0;
  uint64_t late = 0, periods = 0;
};

Phase lockstepPhase(const Daemon& d, int cycles, int clients) {
  std::vector<ChildProcess> load = startClients(d.session, clients, false);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // their pipelines fill
  Phase p;
  p.rtt_us = closedLoop(d.drive, cycles, false).figures.rtt_us;
  stopAll(load);
  return p;
}

Phase realtimePhase(const Daemon& d, int periods, int clients) {
  zmq::context_t ctx(1);
  session::SessionClient s(ctx, d.session);
  std::vector<ChildProcess> load = startClients(d.session, clients, false);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto before = s.status();
  Phase p;
  p.rtt_us = closedLoop(d.drive, periods, true).figures.rtt_us;
  const auto after = s.status();
  stopAll(load);
  p.late = after.late_periods - before.late_periods;
  p.periods = after.step - before.step;
  p.late_share =
      static_cast<double>(p.late) / static_cast<double>(std::max<uint64_t>(1, p.periods));
  return p;
}

std::string row(const char* what, const Phase& p, bool realtime) {
  char b[256];
  if (realtime) {
    std::snprintf(b, sizeof b, "| %s | %.0f / %.0f / %.0f / %.0f | %.3f %% (%llu of %llu) |\n",
                  what, p.rtt_us.p50, p.rtt_us.p90, p.rtt_us.p99, p.rtt_us.max, p.late_share * 100,
                  static_cast<unsigned long long>(p.late),
                  static_cast<unsigned long long>(p.periods));
  } else {
    std::snprintf(b, sizeof b, "| %s | %.0f / %.0f / %.0f / %.0f |\n", what, p.rtt_us.p50,
                  p.rtt_us.p90, p.rtt_us.p99, p.rtt_us.max);
  }
  return b;
}

}  // namespace

int runSessionClient(const std::string& endpoint, int depth, bool silent, int requests) {
  std::signal(SIGTERM, [](int) { g_stop.store(true); });
  zmq::context_t ctx(1);
  zmq::socket_t s = net::makeSocket(ctx, zmq::socket_type::dealer, net::sessionLimits());
  s.set(zmq::sockopt::rcvtimeo, 200);
  s.set(zmq::sockopt::sndtimeo, 1000);
  if (silent) s.set(zmq::sockopt::rcvhwm, 1);  // its replies back up into the daemon
  s.connect(endpoint);
  uint64_t id = 0;
  if (silent) {
    for (int k = 0; k < requests && !g_stop.load(); ++k)
      (void)net::sendOnChannel(s, Channel::kSession, heaviestRead(++id), zmq::send_flags::none);
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return 0;
  }
  int in_flight = 0;
  while (!g_stop.load()) {
    while (in_flight < depth && net::sendOnChannel(s, Channel::kSession, heaviestRead(++id))) {
      ++in_flight;
    }
    zmq::message_t header, m;
    if (!net::receiveOnChannel(s, header, m)) {
      in_flight = 0;  // nothing came back in 200 ms: start a new window
      continue;
    }
    --in_flight;
    v3::SessionReply rep;
    (void)rep.ParseFromArray(m.data(), static_cast<int>(m.size()));  // as a client would
  }
  return 0;
}

namespace {

constexpr int kClients = 10;

// Lockstep: rounds without and with the pipelining clients, alternating.
std::string lockstepIsolation(Daemon& d, int cycles) {
  std::string md;
  char line[512];
  std::vector<Phase> quiet, loaded;
  for (int round = 0; round < 3; ++round) {
    quiet.push_back(lockstepPhase(d, cycles / 3, 0));
    loaded.push_back(lockstepPhase(d, cycles / 3, kClients));
  }
  double worst_quiet = 0, worst_loaded = 0;
  for (const Phase& p : quiet) worst_quiet = std::max(worst_quiet, p.rtt_us.max);
  for (const Phase& p : loaded) worst_loaded = std::max(worst_loaded, p.rtt_us.max);
  md += "Lockstep (ipc), 3 rounds of " + std::to_string(cycles / 3) +
        " cycles each, alternating; the last round's percentiles:\n\n"
        "| clients | round trip (us) |\n|---|---|\n";
  md += row("none", quiet.back(), false);
  md += row("10 pipelining", loaded.back(), false);
  std::snprintf(line, sizeof line,
                "\nWorst round trip over the rounds: %.2f ms without, %.2f ms with the clients: "
                "%.2f ms added (target: below 5 ms).\n",
                worst_quiet / 1e3, worst_loaded / 1e3, (worst_loaded - worst_quiet) / 1e3);
  md += line;
  std::fprintf(stderr, "session isolation, lockstep: worst %.0f us quiet, %.0f us loaded\n",
               worst_quiet, worst_loaded);
  return md;
}

// Memory: three clients that never read, 100 heavy requests each.
std::string silentClientsMemory(Daemon& d, const std::string& session) {
  char line[512];
  zmq::context_t ctx(1);
  session::SessionClient s(ctx, session);
  const long idle = residentKb(d.process.pid());
  std::vector<ChildProcess> silent = startClients(session, 3, true);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const long held = residentKb(d.process.pid());
  const uint64_t dropped = s.status().session_replies_dropped;
  stopAll(silent);
  std::snprintf(line, sizeof line,
                "\nMemory: the daemon's resident set %.1f MB idle, %.1f MB with 3 clients that "
                "sent 100 whole-page requests each and never read (+%.1f MB); %llu requests "
                "were dropped unbuilt. The bound: 4 replies of at most 0.35 MB queued per "
                "client, 4 requests of at most 5 MB taken in.\n",
                static_cast<double>(idle) / 1024, static_cast<double>(held) / 1024,
                static_cast<double>(held - idle) / 1024, static_cast<unsigned long long>(dropped));
  return line;
}

// Realtime at 1 kHz: half the time without the clients, half with.
std::string realtimeIsolation(const std::string& drive, const std::string& session,
                              int realtime_s) {
  std::string md;
  char line[512];
  Daemon d =
      startDaemon(drive, session, "realtime", {"--telemetry", "", "--watchdog-periods", "2000"});
  fillHistory(drive);
  const int periods = realtime_s * 1000 / 2;
  const Phase quiet = realtimePhase(d, periods, 0);
  const Phase loaded = realtimePhase(d, periods, kClients);
  d.process.stop();
  std::snprintf(line, sizeof line,
                "\nRealtime, 1 kHz, %d s without and %d s with the clients; a period is late "
                "when it starts after the next one's deadline:\n\n"
                "| clients | command to feedback (us) | late periods |\n|---|---|---|\n",
                realtime_s / 2, realtime_s / 2);
  md += line;
  md += row("none", quiet, true);
  md += row("10 pipelining", loaded, true);
  std::fprintf(stderr, "session isolation, realtime: late %.3f %% quiet, %.3f %% loaded\n",
               quiet.late_share * 100, loaded.late_share * 100);
  return md;
}

}  // namespace

std::string sessionIsolation(int cycles, int realtime_s) {
  const std::string pid = std::to_string(getpid());
  const std::string drive = "ipc:///tmp/hil-bench-" + pid + "-iso-drive";
  const std::string session = "ipc:///tmp/hil-bench-" + pid + "-iso-session";
  std::string md =
      "\n## Session isolation\n\n"
      "The lease holder (the bench's controller loop) runs while 10 `hil-bench "
      "session-client` processes each keep 4 ground-truth history requests in flight (a "
      "whole page each, the heaviest read a client may send), in the same run as without "
      "them. Round trip: command to its feedback (us, p50 / p90 / p99 / max).\n\n";
  {
    Daemon d = startDaemon(drive, session, "lockstep", {"--telemetry", ""});
    fillHistory(drive);
    md += lockstepIsolation(d, cycles);
    md += silentClientsMemory(d, session);
    d.process.stop();
  }
  md += realtimeIsolation(drive, session, realtime_s);
  return md;
}

}  // namespace hil::bench
