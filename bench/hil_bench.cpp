// hil-bench: the vertical slice's speed and memory figures, each beside a bare limit
// measured in the same run, so that overheads are ratios, not absolute numbers.
//   lockstep: closed loop (daemon and controller in separate processes) over ipc and tcp,
//             against the bare ZeroMQ limit: minimal lockstep clients (C++ on libzmq,
//             pyzmq) against the same daemon, the better of the two (zmq_baseline.h);
//   plant:    one 1 ms control period of the 5-DOF elastic arm; by drive train, elastic
//             against rigid;
//   realtime: 1 kHz for N s, late periods and command-to-feedback latency, against a
//             bare clock_nanosleep loop;
//   memory:   the daemon's peak resident set.
#include <sys/resource.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "bench_support.h"
#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/model/rigid_body_model.h"
#include "hil/net/socket_factory.h"
#include "hil/sdk/joint_angles.h"
#include "hil/sdk/zmq_drive_link.h"
#include "hil/session/session_client.h"
#include "hil/util/child_process.h"
#include "hil/v3/telemetry.pb.h"
#include "session_load.h"
#include "shm_baseline.h"
#include "shm_ping_pong.h"
#include "soak.h"
#include "zmq_baseline.h"

namespace {

using namespace hil::bench;

// ---- bare limits ---------------------------------------------------------------------

// Echo server for the ping-pong: replies with a fixed-size frame to every request.
int runPong(const std::string& endpoint, size_t reply_bytes) {
  zmq::context_t ctx(1);
  zmq::socket_t s = hil::net::makeSocket(ctx, zmq::socket_type::router, hil::net::driveLimits());
  s.bind(endpoint);
  const std::string reply(reply_bytes, 'r');
  for (;;) {
    zmq::message_t id, body;
    if (!s.recv(id)) continue;
    (void)s.recv(body);
    if (body.size() == 0) return 0;  // empty frame: stop
    s.send(id, zmq::send_flags::sndmore);
    s.send(zmq::buffer(reply));
  }
}

LoopFigures pingPong(const std::string& endpoint, size_t request_bytes, size_t reply_bytes, int n) {
  auto pong = hil::ChildProcess::start({hil::executableDir() + "/hil-bench", "pong", "--endpoint",
                                        endpoint, "--reply-bytes", std::to_string(reply_bytes)});
  zmq::context_t ctx(1);
  zmq::socket_t s = hil::net::makeSocket(ctx, zmq::socket_type::dealer, hil::net::driveLimits());
  s.connect(endpoint);
  const std::string req(request_bytes, 'q');
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  zmq::message_t m;
  for (int i = 0; i < 200; ++i) {  // warm-up (and wait for the bind)
    s.send(zmq::buffer(req));
    (void)s.recv(m);
  }
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    const auto a = Clock::now();
    s.send(zmq::buffer(req));
    (void)s.recv(m);
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  s.send(zmq::message_t(), zmq::send_flags::none);
  pong.wait(std::chrono::milliseconds(2000));
  return {n / total, percentiles(rtt)};
}

// ---- the plant alone -----------------------------------------------------------------

std::string machine();
std::string today();

struct PlantFigures {
  double plant_step_us;   // ArmPlant::step for one 1 ms period (10 substeps)
  double core_period_us;  // the whole emulator period: drives, plant, sensors, history
};

// One control period of `cfg`'s plant alone, then of its whole emulator core.
PlantFigures plantCost(hil::emu::EmulatorConfig cfg, int n, double payload_kg) {
  hil::emu::ArmPlant plant(cfg.plant);
  hil::emu::PlantState s = plant.equilibrium(cfg.plant.home, payload_kg);
  hil::emu::PlantInput in{};
  for (int i = 0; i < plant.dof(); ++i) {
    in.motor_torque_target[static_cast<size_t>(i)] = 0.01 * (i + 1);
  }
  for (int i = 0; i < 500; ++i) plant.step(in, s);
  auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) plant.step(in, s);
  const double step_us = seconds(Clock::now() - t0) / n * 1e6;

  hil::emu::EmulatorCore core(cfg);
  hil::DriveCommandFrame c;
  c.joint_count = core.dof();
  c.enable = true;
  t0 = Clock::now();
  for (int i = 1; i <= n; ++i) {
    c.sequence = static_cast<uint64_t>(i);
    core.accept(c);
    core.advance();
  }
  return {step_us, seconds(Clock::now() - t0) / n * 1e6};
}

PlantFigures plantCost(int n) {
  return plantCost(hil::emu::loadEmulatorConfig(kSrc + "/configs/emulator/dobdpf.yaml"), n, 2.2);
}

// Each case's plant period in alternating rounds (medians of 5), as a table with the
// ratio per substep to the first case.
std::string plantTable(
    const std::vector<std::pair<const char*, const hil::emu::EmulatorConfig*>>& cases, int n) {
  std::vector<std::vector<double>> us(cases.size());
  for (int round = 0; round < 5; ++round) {
    for (size_t k = 0; k < cases.size(); ++k) {
      us[k].push_back(plantCost(*cases[k].second, n, 0.0).plant_step_us);
    }
  }
  std::string out =
      "\n## Plant by drive train\n\n`build/bin/hil-bench plant`, " + today() + ", " + machine() +
      ". One control period of the plant alone (no payload), medians of 5 alternating rounds "
      "of " +
      std::to_string(n) +
      " periods.\n\n| arm | substeps per period | us per period | us "
      "per substep | ratio per substep to the elastic arm |\n|---|---|---|---|---|\n";
  double base = 0.0;
  for (size_t k = 0; k < cases.size(); ++k) {
    std::sort(us[k].begin(), us[k].end());
    const int sub = cases[k].second->plant.substeps_per_period;
    const double per_sub = us[k][2] / sub;
    if (k == 0) base = per_sub;
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %d | %.1f | %.2f | %.2f |\n", cases[k].first, sub,
                  us[k][2], per_sub, per_sub / base);
    out += line;
  }
  return out;
}

// What a rigid drive train costs against an elastic one, in alternating rounds: the
// DOB-DPF arm as configured (elastic), without its drive-train errors, also stepped by the
// semi-implicit Euler it had before, the same arm with every joint rigid (the armature
// solve and friction impulses each substep), the 2-link arm (rigid, 20 substeps of
// 0.5 ms per 10 ms period) and the RV-2AJ (rigid, 2 substeps of 0.1 ms per 0.2 ms), each
// also by Euler. Per period and per substep, medians of 5 rounds.
std::string plantKinds(int n) {
  using hil::emu::EmulatorConfig;
  const EmulatorConfig elastic =
      hil::emu::loadEmulatorConfig(kSrc + "/configs/emulator/dobdpf.yaml");
  EmulatorConfig rigid = elastic;
  for (auto& j : rigid.plant.joints) {
    j.kind = hil::emu::JointDriveTrain::Kind::kRigid;
    j.errors = {};
  }
  // Issue 13's changes one at a time: the motor sides' bristle friction (in place of the
  // stick/slip impulse), the drive trains' error sources, and velocity Verlet in place of
  // semi-implicit Euler.
  EmulatorConfig impulse = elastic;
  for (auto& j : impulse.plant.joints) j.errors.presliding = 0.0;
  EmulatorConfig ideal = elastic;
  for (auto& j : ideal.plant.joints) j.errors = {};
  EmulatorConfig euler = ideal;
  euler.plant.integrator = hil::emu::PlantModel::Integrator::kSemiImplicitEuler;
  const EmulatorConfig two =
      hil::emu::loadEmulatorConfig(kSrc + "/configs/emulator/planar_2link.yaml");
  const EmulatorConfig rv2aj =
      hil::emu::loadEmulatorConfig(kSrc + "/configs/emulator/rv2aj_fast.yaml");
  // Rigid arms by Euler: what they were stepped by before Verlet reached them.
  EmulatorConfig two_euler = two, rv2aj_euler = rv2aj;
  two_euler.plant.integrator = rv2aj_euler.plant.integrator =
      hil::emu::PlantModel::Integrator::kSemiImplicitEuler;
  const std::vector<std::pair<const char*, const EmulatorConfig*>> cases = {
      {"DOB-DPF 5-DOF, elastic (as configured: Verlet, error sources, bristles)", &elastic},
      {"DOB-DPF 5-DOF, elastic, stick/slip impulse in place of the bristles", &impulse},
      {"DOB-DPF 5-DOF, elastic, Verlet, no drive-train errors", &ideal},
      {"DOB-DPF 5-DOF, elastic, semi-implicit Euler, no errors (before)", &euler},
      {"DOB-DPF 5-DOF, every joint rigid", &rigid},
      {"2-link, rigid (as configured: Verlet)", &two},
      {"2-link, rigid, semi-implicit Euler (before)", &two_euler},
      {"RV-2AJ, rigid, 0.2 ms period (as configured: Verlet)", &rv2aj},
      {"RV-2AJ, rigid, 0.2 ms period, semi-implicit Euler (before)", &rv2aj_euler}};
  return plantTable(cases, n);
}

// The emulator period with eleven faults active in every period (the channel's draws and
// delivery queue, feedback latency, sensor and drive faults) against the same core without
// a schedule, in alternating rounds: the cost of fault injection as a ratio.
std::string faultCost(int n) {
  hil::emu::EmulatorConfig cfg =
      hil::emu::loadEmulatorConfig(kSrc + "/configs/emulator/dobdpf.yaml");
  cfg.watchdog_periods = 1u << 30;
  std::vector<hil::FaultSpecText> faults;
  for (const char* kind :
       {"channel.jitter", "channel.reorder", "channel.duplicate", "channel.feedback_delay",
        "channel.loss", "tracker.noise", "tracker.offset", "encoder.missed_counts",
        "drive.voltage_offset", "encoder.stuck", "drive.stuck_output"}) {
    hil::FaultSpecText f;
    f.kind = kind;
    f.duration_s = 1e5;
    if (std::string(kind) == "channel.loss") f.parameters["probability"] = 0.01;
    faults.push_back(f);
  }
  const hil::FaultScheduleText schedule{5, faults};
  hil::WireError e;
  auto period_us = [&](bool with_faults) {
    hil::emu::EmulatorCore core(cfg);
    if (with_faults && !core.setFaultSchedule(schedule, e)) throw std::runtime_error(e.message);
    hil::DriveCommandFrame c;
    c.joint_count = core.dof();
    c.enable = true;
    const auto t0 = Clock::now();
    for (int i = 1; i <= n; ++i) {
      c.sequence = static_cast<uint64_t>(i);
      core.accept(c);
      core.advance();
    }
    return seconds(Clock::now() - t0) / n * 1e6;
  };
  std::vector<double> clean, faulted;
  for (int round = 0; round < 5; ++round) {
    clean.push_back(period_us(false));
    faulted.push_back(period_us(true));
  }
  std::sort(clean.begin(), clean.end());
  std::sort(faulted.begin(), faulted.end());
  char line[512];
  std::snprintf(line, sizeof line,
                "\n## Fault injection\n\nOne emulator period (lockstep core, no sockets), "
                "%d periods per round, 5 rounds alternating; medians:\n\n"
                "| core | period (us) | ratio |\n|---|---|---|\n"
                "| no schedule | %.1f | 1.00 |\n"
                "| 11 faults active in every period | %.1f | %.2f |\n",
                n, clean[2], faulted[2], faulted[2] / clean[2]);
  return line;
}

// ---- the closed loop against a real daemon ------------------------------------------

// ---- realtime baseline -----------------------------------------------------------------

struct SleepFigures {
  double late_share;  // wake-ups after the next deadline
  Percentiles wake_us;
};

SleepFigures bareSleepLoop(int periods) {
  std::vector<double> wake;
  wake.reserve(static_cast<size_t>(periods));
  int64_t deadline = monotonicNs() + 1'000'000;
  int late = 0;
  for (int k = 0; k < periods; ++k) {
    timespec ts{deadline / 1'000'000'000, deadline % 1'000'000'000};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const int64_t now = monotonicNs();
    wake.push_back(static_cast<double>(now - deadline) / 1e3);
    if (now >= deadline + 1'000'000) ++late;
    deadline += 1'000'000;
  }
  return {static_cast<double>(late) / periods, percentiles(wake)};
}

std::string machine() {
  utsname u{};
  uname(&u);
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown cpu";
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores, " +
         u.sysname + " " + u.release;
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string fmtP(const Percentiles& p) {
  char b[128];
  std::snprintf(b, sizeof b, "%.0f / %.0f / %.0f / %.0f", p.p50, p.p90, p.p99, p.max);
  return b;
}

// A telemetry observer of its own: counts PeriodRecords until the stream has been quiet
// for a second after its first frame, then prints the count and the sequence gaps. It
// runs at nice 10, as a monitoring client on the emulator's own host should: on this
// 2-core machine three observers parsing 6000 records a second each otherwise take CPU
// time from the two processes of the loop (observers on another machine take none).
int runObserver(const std::string& endpoint) {
  (void)setpriority(PRIO_PROCESS, 0, 10);
  zmq::context_t ctx(1);
  zmq::socket_t sub = hil::net::makeSocket(ctx, zmq::socket_type::sub, hil::net::telemetryLimits());
  sub.set(zmq::sockopt::subscribe, "");
  sub.connect(endpoint);
  uint64_t frames = 0, last = 0, lost = 0;
  zmq::message_t m;
  hil::v3::TelemetryBatch batch;
  auto idle_since = Clock::now();
  while (frames == 0 || Clock::now() - idle_since < std::chrono::seconds(1)) {
    zmq::pollitem_t item{sub.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) != 1) {
      if (frames == 0 && Clock::now() - idle_since > std::chrono::seconds(60)) break;
      continue;
    }
    while (sub.recv(m, zmq::recv_flags::dontwait)) {
      if (!batch.ParseFromArray(m.data(), static_cast<int>(m.size()))) continue;
      for (const hil::v3::PeriodRecord& r : batch.records()) {
        if (last && r.sequence() > last + 1) lost += r.sequence() - last - 1;
        last = r.sequence();
        ++frames;
      }
    }
    idle_since = Clock::now();
  }
  std::printf("%llu %llu\n", static_cast<unsigned long long>(frames),
              static_cast<unsigned long long>(lost));
  return 0;
}

// Telemetry and recording against the plain lockstep loop (ipc), in alternating rounds.
struct OutputFigures {
  double plain, observed, recorded;  // closed-loop cycles/s, medians of the rounds
  uint64_t observer_frames = 0, observer_lost = 0, cycles_per_round = 0;
};

OutputFigures outputCost(int cycles) {
  const std::string pid = std::to_string(getpid());
  const std::string drive = "ipc:///tmp/hil-bench-" + pid + "-out-drive";
  const std::string session = "ipc:///tmp/hil-bench-" + pid + "-out-session";
  const std::string telemetry = "ipc:///tmp/hil-bench-" + pid + "-out-telemetry";
  const std::string rec = "/tmp/hil-bench-" + pid + ".hilrec";
  constexpr int kRounds = 5;
  const int n = cycles / kRounds;
  std::vector<double> plain, observed, recorded;
  OutputFigures f{};
  f.cycles_per_round = static_cast<uint64_t>(n);
  for (int round = 0; round < kRounds; ++round) {
    {
      Daemon d = startDaemon(drive, session, "lockstep", {"--telemetry", ""});
      plain.push_back(closedLoop(drive, n, false).figures.cycles_per_s);
      d.process.stop();
    }
    {
      Daemon d = startDaemon(drive, session, "lockstep", {"--telemetry", telemetry});
      std::vector<hil::ChildProcess> obs;
      for (int i = 0; i < 3; ++i) {
        obs.push_back(hil::ChildProcess::start(
            {hil::executableDir() + "/hil-bench", "observe", "--endpoint", telemetry},
            "/tmp/hil-bench-" + pid + "-observer" + std::to_string(i) + ".log"));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // subscriptions settle
      observed.push_back(closedLoop(drive, n, false).figures.cycles_per_s);
      for (size_t i = 0; i < obs.size(); ++i) {
        (void)obs[i].wait(std::chrono::seconds(30));
        std::ifstream in("/tmp/hil-bench-" + pid + "-observer" + std::to_string(i) + ".log");
        uint64_t frames = 0, lost = 0;
        in >> frames >> lost;
        f.observer_frames += frames;
        f.observer_lost += lost;
      }
      d.process.stop();
    }
    {
      Daemon d = startDaemon(drive, session, "lockstep", {"--telemetry", "", "--record", rec});
      recorded.push_back(closedLoop(drive, n, false).figures.cycles_per_s);
      d.process.stop();
      std::filesystem::remove(rec);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  f.plain = median(plain);
  f.observed = median(observed);
  f.recorded = median(recorded);
  return f;
}

std::string formatOutputs(const OutputFigures& f) {
  char line[900];
  std::snprintf(line, sizeof line,
                "\n## Telemetry and recording\n\n"
                "Lockstep closed loop over ipc as above, in 5 rounds of %llu cycles alternating "
                "three daemons: telemetry off; telemetry on with three observer processes "
                "subscribed (at nice 10; each parses every record); recording on (telemetry "
                "off). Medians of the rounds.\n\n"
                "| daemon | closed loop cycles/s | ratio to plain |\n|---|---|---|\n"
                "| plain | %.0f | 1.00 |\n| 3 telemetry observers | %.0f | %.2f |\n"
                "| recording | %.0f | %.2f |\n\n"
                "The observers received %llu frames in all (%llu lost to their queues).\n",
                static_cast<unsigned long long>(f.cycles_per_round), f.plain, f.observed,
                f.observed / f.plain, f.recorded, f.recorded / f.plain,
                static_cast<unsigned long long>(f.observer_frames),
                static_cast<unsigned long long>(f.observer_lost));
  return line;
}

// ---- drive transports: ZeroMQ ipc against the co-located fast path --------------------

struct TransportRow {
  const char* name = "";
  std::string drive;          // the endpoint, daemon and controller alike
  int64_t bare_spin_ns = -1;  // -1: ZeroMQ, the bare limit is the minimal clients' (zmqBaseline)
  std::vector<double> loop, bare, cpp, py;
  Percentiles rtt{}, bare_rtt{};
};

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One round of one transport: the closed loop against a fresh daemon, then its bare
// limit. ZeroMQ: the minimal lockstep clients against the same daemon (their round trip
// includes the daemon's period). shm://: the two rings alone plus one emulator period.
void transportRound(TransportRow& t, const std::string& session, int n, const std::string& config) {
  Daemon d = startDaemon(t.drive, session, "lockstep", {"--telemetry", "", "--config", config});
  ClosedLoop loop;
  ZmqBaseline zmq;
  try {
    loop = closedLoop(t.drive, n, false);
    if (t.bare_spin_ns < 0) zmq = zmqBaseline(t.drive, n);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(t.name) + ": " + e.what());
  }
  d.process.stop();
  t.loop.push_back(loop.figures.cycles_per_s);
  t.rtt = loop.figures.rtt_us;
  if (t.bare_spin_ns < 0) {
    t.cpp.push_back(zmq.cpp.cycles_per_s);
    t.py.push_back(zmq.py);
    t.bare.push_back(zmq.limit());
    t.bare_rtt = zmq.cpp.rtt_us;
    return;
  }
  const LoopFigures bare = shmPingPong(loop.request_bytes, loop.reply_bytes, n, t.bare_spin_ns);
  const double core_us = plantCost(hil::emu::loadEmulatorConfig(config), 2000, 2.2).core_period_us;
  t.bare.push_back(1.0 / (1.0 / bare.cycles_per_s + core_us * 1e-6));
  t.bare_rtt = bare.rtt_us;
}

// `config`: the emulator's (the transport's share of a cycle falls as the plant's cost
// rises, so the ratios are the plant's too).
std::string lockstepTransports(int cycles, const std::string& config) {
  const std::string base = "ipc:///tmp/hil-bench-" + std::to_string(getpid()) + "-tr";
  const std::string shm = "shm://hil-bench-" + std::to_string(getpid());
  std::vector<TransportRow> rows(4);
  rows[0].name = "ZeroMQ ipc", rows[0].drive = base + "-drive";
  rows[1].name = "ZeroMQ tcp (loopback)", rows[1].drive = "tcp://127.0.0.1:47103";
  rows[2].name = "shm", rows[2].drive = shm, rows[2].bare_spin_ns = 0;
  rows[3].name = "shm, 50 us spin", rows[3].drive = shm + "?spin_us=50";
  rows[3].bare_spin_ns = 50'000;
  constexpr int kRounds = 5;
  for (int round = 0; round < kRounds; ++round) {
    for (TransportRow& t : rows) transportRound(t, base + "-session", cycles / kRounds, config);
  }
  std::ostringstream md;
  md << "\n## Drive transports, lockstep (" << std::filesystem::path(config).filename().string()
     << ", emulator period "
     << plantCost(hil::emu::loadEmulatorConfig(config), 2000, 2.2).core_period_us << " us)\n\n"
     << "The closed loop over ZeroMQ (ipc, tcp on loopback) and over the co-located fast path\n"
     << "(shm://: a memfd ring each way, futex wake-ups; with and without a 50 us spin before\n"
     << "sleeping), " << cycles << " cycles each in " << kRounds
     << " alternating rounds (medians), beside the bare limit of each. ZeroMQ:\n"
     << "the better of two minimal lockstep clients (C++ on libzmq with the drive channel's\n"
     << "socket options, pyzmq) against the same daemon, right after the closed loop; its\n"
     << "round trip is the C++ client's. shm://: the two rings alone plus one emulator period.\n"
     << "Ratios against the ZeroMQ ipc bare limit of the same run.\n\n"
     << "| transport | closed loop cycles/s | vs ZeroMQ ipc limit | round trip p50 / p90 / p99 / "
        "max (us) | bare round trip p50 / p99 (us) | minimal C++ / pyzmq cycles/s | bare limit "
        "cycles/s | of its limit |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const double zmq_limit = medianOf(rows[0].bare);
  char line[512];
  for (const TransportRow& t : rows) {
    const double rate = medianOf(t.loop), bare = medianOf(t.bare);
    char minimal[64] = "-";
    if (!t.cpp.empty()) {
      std::snprintf(minimal, sizeof minimal, "%.0f / %.0f", medianOf(t.cpp), medianOf(t.py));
    }
    std::snprintf(line, sizeof line, "| %s | %.0f | %.2f | %s | %.1f / %.1f | %s | %.0f | %.2f |\n",
                  t.name, rate, rate / zmq_limit, fmtP(t.rtt).c_str(), t.bare_rtt.p50,
                  t.bare_rtt.p99, minimal, bare, rate / bare);
    md << line;
    std::fprintf(stderr, "%s: closed loop %.0f/s (%.2fx the ZeroMQ ipc limit, %.2fx its own)\n",
                 t.name, rate, rate / zmq_limit, rate / bare);
  }
  return md.str();
}

struct RealtimeFigures {
  double late_share;
  uint64_t late, periods;
  Percentiles latency_us;
  long peak_rss_kb;
};

// A realtime daemon on `drive` and the bench's controller for `periods` of it. A lenient
// watchdog: this shared machine stalls a process for 20 ms now and then, and a tripped
// watchdog ends the lease (the measurement, not the watchdog, is the point).
RealtimeFigures realtimeOver(const std::string& drive, const std::string& session, int periods) {
  Daemon d = startDaemon(drive, session, "realtime",
                         {"--telemetry", session + "-telemetry", "--watchdog-periods", "2000"});
  const ClosedLoop rt = closedLoop(drive, periods, true);
  zmq::context_t ctx(1);
  hil::session::SessionClient sc(ctx, session);
  const auto st = sc.status();
  const long rss_kb = peakRssKb(d.process.pid());
  d.process.stop();
  return {
      static_cast<double>(st.late_periods) / static_cast<double>(std::max<uint64_t>(1, st.step)),
      st.late_periods, st.step, rt.figures.rtt_us, rss_kb};
}

// Realtime at 1 kHz over each transport, alternating halves: the late-period share and
// the command-to-feedback latency (the fast path must be no worse).
std::string realtimeTransports(int realtime_s) {
  if (realtime_s <= 0) return {};  // --realtime-s 0: the lockstep rounds only
  const std::string base = "ipc:///tmp/hil-bench-" + std::to_string(getpid()) + "-rtt";
  const std::string drives[2] = {base + "-drive", "shm://hil-bench-rt-" + std::to_string(getpid())};
  std::vector<RealtimeFigures> got[2];
  for (int half = 0; half < 2; ++half) {
    for (int t = 0; t < 2; ++t)
      got[t].push_back(realtimeOver(drives[t], base + "-session", realtime_s * 500));
  }
  std::ostringstream md;
  md << "\n## Drive transports, realtime 1 kHz (" << realtime_s
     << " s each, in two alternating halves)\n\n"
     << "| transport | late periods | command-to-feedback p50 / p90 / p99 / max (us), last half "
        "|\n|---|---|---|\n";
  char line[256];
  for (int t = 0; t < 2; ++t) {
    const uint64_t late = got[t][0].late + got[t][1].late;
    const uint64_t periods = got[t][0].periods + got[t][1].periods;
    std::snprintf(
        line, sizeof line, "| %s | %.3f %% (%llu of %llu) | %s |\n", t == 0 ? "ZeroMQ ipc" : "shm",
        100.0 * static_cast<double>(late) / static_cast<double>(std::max<uint64_t>(1, periods)),
        static_cast<unsigned long long>(late), static_cast<unsigned long long>(periods),
        fmtP(got[t][1].latency_us).c_str());
    md << line;
  }
  return md.str();
}

// The drive SDK's examples (examples/cpp/joint_pd, built here as hil-example-joint-pd,
// and examples/python/joint_pd.py) on a lockstep daemon; their rate from their own last
// line ("cycles N, rate R cycles/s").
double exampleRate(const std::vector<std::string>& argv, const std::string& what) {
  const std::string out = "/tmp/hil-bench-" + std::to_string(getpid()) + "-example.txt";
  const auto code = hil::ChildProcess::start(argv, out).wait(std::chrono::minutes(10));
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.rfind("rate ");
  if (code != 0 || at == std::string::npos) {
    throw std::runtime_error(what + " did not run: " + text);
  }
  return std::stod(text.substr(at + 5));
}

struct SdkRow {
  const char* name;
  std::string drive;
  std::vector<double> cpp, py, bare, rings;
};

// One round of one transport: the two examples against a fresh daemon, then on it the
// limit: the minimal clients (shm://: on the SDK's link alone; ZeroMQ: C++ and pyzmq), and
// for shm:// also the rings alone plus one emulator period.
void sdkRound(SdkRow& row, const std::string& session, int n) {
  const std::string config = kSrc + "/configs/emulator/dobdpf.yaml";
  Daemon d = startDaemon(row.drive, session, "lockstep", {"--telemetry", ""});
  const std::string cycles = std::to_string(n);
  row.cpp.push_back(exampleRate(
      {hil::executableDir() + "/hil-example-joint-pd", "--drive", row.drive, "--cycles", cycles},
      "the C++ example"));
  row.py.push_back(
      exampleRate({"/usr/bin/env", "PYTHONPATH=" + kSrc + "/client/python", "/usr/bin/python3",
                   kSrc + "/examples/python/joint_pd.py", "--drive", row.drive, "--cycles", cycles},
                  "the Python example"));
  if (row.drive.rfind("shm://", 0) == 0) {
    row.bare.push_back(minimalShmLoop(row.drive, n).cycles_per_s);
    const ClosedLoop sizes = closedLoop(row.drive, 200, false);
    d.process.stop();
    const LoopFigures bare = shmPingPong(sizes.request_bytes, sizes.reply_bytes, n, 0);
    const double core_us =
        plantCost(hil::emu::loadEmulatorConfig(config), 2000, 0.0).core_period_us;
    row.rings.push_back(1.0 / (1.0 / bare.cycles_per_s + core_us * 1e-6));
    return;
  }
  row.bare.push_back(zmqBaseline(row.drive, n).limit());
  d.process.stop();
}

std::string sdkExamples(int cycles) {
  const std::string pid = std::to_string(getpid());
  std::vector<SdkRow> rows{
      {"shm", "shm://hil-bench-" + pid + "-sdk", {}, {}, {}, {}},
      {"ZeroMQ ipc", "ipc:///tmp/hil-bench-" + pid + "-sdk-drive", {}, {}, {}, {}}};
  constexpr int kRounds = 5;
  for (int round = 0; round < kRounds; ++round) {
    for (SdkRow& r : rows)
      sdkRound(r, "ipc:///tmp/hil-bench-" + pid + "-sdk-session", cycles / kRounds);
  }
  std::ostringstream md;
  md << "\n## The drive SDK's examples (issue 28)\n\n"
     << "`examples/cpp/joint_pd` and `examples/python/joint_pd.py` (a joint PD with gravity\n"
     << "compensation from hil_arm::Model, Robot::control) holding the DOB-DPF unit's home on a\n"
     << "lockstep daemon, " << cycles << " cycles each in " << kRounds
     << " alternating rounds (medians), beside the transport's limit\n"
     << "in the same round on the same daemon: a minimal lockstep client (shm://: the SDK's link\n"
     << "alone, no Robot; ZeroMQ ipc: the better of C++ on libzmq and pyzmq); for shm:// also\n"
     << "its two rings alone plus one emulator period, which leave out the daemon's side.\n\n"
     << "| transport | C++ example cycles/s | of the limit | Python example cycles/s | "
        "Python / C++ | limit cycles/s | rings + period cycles/s | of rings + period |\n"
        "|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const SdkRow& r : rows) {
    const double cpp = medianOf(r.cpp), py = medianOf(r.py), bare = medianOf(r.bare);
    std::snprintf(line, sizeof line, "| %s | %.0f | %.2f | %.0f | %.2f | %.0f |", r.name, cpp,
                  cpp / bare, py, py / cpp, bare);
    md << line;
    if (r.rings.empty()) {
      md << " - | - |\n";
    } else {
      std::snprintf(line, sizeof line, " %.0f | %.2f |\n", medianOf(r.rings),
                    cpp / medianOf(r.rings));
      md << line;
    }
  }
  return md.str();
}

// The closed loop over ipc and tcp against the bare limit and a ping-pong, in rounds; the
// daemon's peak RSS goes into `rss_kb`.
std::string lockstepClosedLoop(int cycles, long& rss_kb) {
  std::ostringstream md;
  char line[512];
  const std::string pid = std::to_string(getpid());
  md << "## Lockstep closed loop\n\n"
     << "Daemon (`hil-emulator`) and controller (the real drive client and semi-closed loop,\n"
     << "holding the home pose) in separate processes, " << cycles
     << " cycles in all, in 5 rounds,\n"
     << "each followed on the same daemon by the bare limit: the better of two minimal lockstep\n"
     << "clients (C++ on libzmq with the drive channel's socket options, and pyzmq), one command\n"
     << "in flight. A DEALER/ROUTER ping-pong of the same message sizes between two processes\n"
     << "is shown beside them (no daemon). Rates are the medians of the rounds; round-trip\n"
     << "percentiles are from the last round.\n\n"
     << "| transport | closed loop cycles/s | round trip p50 / p90 / p99 / max (us) | ping-pong "
        "cycles/s | minimal C++ cycles/s | minimal pyzmq cycles/s | bare limit cycles/s | ratio "
        "|\n"
     << "|---|---|---|---|---|---|---|---|\n";
  // The machines are shared: closed loop and ping-pong alternate over several rounds and
  // the medians are compared, so that a burst of load hits both alike.
  constexpr int kRounds = 5;
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (const std::string transport : {"ipc", "tcp"}) {
    const std::string drive =
        transport == "ipc" ? "ipc:///tmp/hil-bench-" + pid + "-drive" : "tcp://127.0.0.1:47101";
    const std::string session = "ipc:///tmp/hil-bench-" + pid + "-session";
    const std::string pp_ep =
        transport == "ipc" ? "ipc:///tmp/hil-bench-" + pid + "-pp" : "tcp://127.0.0.1:47102";
    std::vector<double> loop_rates, pp_rates, cpp_rates, py_rates, bare_rates;
    ClosedLoop loop;
    for (int round = 0; round < kRounds; ++round) {
      Daemon d = startDaemon(drive, session, "lockstep");
      loop = closedLoop(drive, cycles / kRounds, false);
      const ZmqBaseline zmq = zmqBaseline(drive, cycles / kRounds);
      rss_kb = std::max(rss_kb, peakRssKb(d.process.pid()));
      d.process.stop();
      const LoopFigures pp =
          pingPong(pp_ep, loop.request_bytes, loop.reply_bytes, cycles / kRounds);
      loop_rates.push_back(loop.figures.cycles_per_s);
      pp_rates.push_back(pp.cycles_per_s);
      cpp_rates.push_back(zmq.cpp.cycles_per_s);
      py_rates.push_back(zmq.py);
      bare_rates.push_back(zmq.limit());
    }
    const double rate = median(loop_rates), pp = median(pp_rates), bare = median(bare_rates);
    std::snprintf(line, sizeof line, "| %s | %.0f | %s | %.0f | %.0f | %.0f | %.0f | %.2f |\n",
                  transport.c_str(), rate, fmtP(loop.figures.rtt_us).c_str(), pp, median(cpp_rates),
                  median(py_rates), bare, rate / bare);
    md << line;
    std::fprintf(stderr, "%s: closed loop %.0f/s, ping-pong %.0f/s (%zu B / %zu B), bare %.0f/s\n",
                 transport.c_str(), rate, pp, loop.request_bytes, loop.reply_bytes, bare);
  }
  return md.str();
}

// Realtime: the bare sleep loop first, then the daemon at 1 kHz; its peak RSS goes into
// `rss_kb`.
std::string realtimeSection(int realtime_s, long& rss_kb) {
  std::ostringstream md;
  char line[512];
  const std::string pid = std::to_string(getpid());
  const int periods = realtime_s * 1000;
  const SleepFigures bare = bareSleepLoop(periods);
  const std::string drive = "ipc:///tmp/hil-bench-" + pid + "-rt-drive";
  const std::string session = "ipc:///tmp/hil-bench-" + pid + "-rt-session";
  const RealtimeFigures rt = realtimeOver(drive, session, periods);
  rss_kb = std::max(rss_kb, rt.peak_rss_kb);
  md << "\n## Realtime, 1 kHz for " << realtime_s << " s\n\n"
     << "A period is late when it starts after the next period's deadline. Command-to-feedback\n"
     << "latency: from sending a command to receiving the first feedback that carries it (the\n"
     << "emulator latches commands at its period boundary, so up to one period plus wake-up).\n\n"
     << "| figure | bare clock_nanosleep loop | emulator daemon |\n|---|---|---|\n";
  std::snprintf(line, sizeof line, "| late periods | %.3f %% | %.3f %% (%llu of %llu) |\n",
                bare.late_share * 100, rt.late_share * 100,
                static_cast<unsigned long long>(rt.late),
                static_cast<unsigned long long>(rt.periods));
  md << line;
  md << "| wake-up after deadline p50 / p90 / p99 / max (us) | " << fmtP(bare.wake_us)
     << " | - |\n";
  md << "| command-to-feedback p50 / p90 / p99 / max (us) | - | " << fmtP(rt.latency_us) << " |\n";
  return md.str();
}

int runAll(int cycles, int realtime_s, const std::string& out_path) {
  std::ostringstream md;
  char line[512];
  md << "# Benchmark results\n\n"
     << "Machine: " << machine() << "  \nDate: " << today()
     << "  \nCommand: `bash bench/run.sh` (build/bin/hil-bench all). Release build "
        "(RelWithDebInfo, -O2).\n\n";

  const PlantFigures plant = plantCost(20000);
  std::fprintf(stderr, "plant: %.1f us per period, core %.1f us\n", plant.plant_step_us,
               plant.core_period_us);

  long rss_kb = 0;
  md << lockstepClosedLoop(cycles, rss_kb);
  md << lockstepTransports(cycles, kSrc + "/configs/emulator/dobdpf.yaml");
  md << realtimeTransports(realtime_s / 3);
  const OutputFigures outputs = outputCost(cycles);
  md << formatOutputs(outputs);
  md << faultCost(4000);
  md << sessionIsolation(cycles / 5, realtime_s / 3);
  md << plantKinds(5000);
  std::snprintf(
      line, sizeof line,
      "\n## Plant\n\n| figure | value |\n|---|---|\n| plant step, one 1 ms period (10 substeps, "
      "5-DOF elastic arm, 2.2 kg) | %.1f us |\n"
      "| whole emulator period (drives, plant, encoders, tracker, truth history) | %.1f us |\n",
      plant.plant_step_us, plant.core_period_us);
  md << line;
  md << realtimeSection(realtime_s, rss_kb);
  std::snprintf(
      line, sizeof line,
      "\n## Memory\n\n| figure | value |\n|---|---|\n| daemon peak RSS (VmHWM) | %.1f MB |\n",
      static_cast<double>(rss_kb) / 1024.0);
  md << line;
  std::ofstream(out_path) << md.str();
  std::fprintf(stderr, "%s", md.str().c_str());
  return 0;
}

// The command line: every subcommand's options, and which subcommand was given.
struct BenchArgs {
  int cycles = 50000, realtime_s = 30;
  std::string out = kSrc + "/bench/RESULTS.md";
  std::string endpoint;
  std::string transport_config = kSrc + "/configs/emulator/dobdpf.yaml";
  int depth = 4, requests = 100;
  bool silent = false;
  hil::bench::SoakOptions soak_opt;
  double hz = 5;
  std::string observe_ep;
  size_t reply_bytes = 150;
  CLI::App *plant = nullptr, *outputs = nullptr, *faults = nullptr, *transports = nullptr,
           *isolation = nullptr, *client = nullptr, *soak = nullptr, *soak_observer = nullptr,
           *poller = nullptr, *observe = nullptr, *sdk = nullptr, *pong = nullptr;
};

// The subcommands that measure.
void addMeasurements(CLI::App& app, BenchArgs& a) {
  auto* all = app.add_subcommand("all", "run every benchmark and write the results");
  all->add_option("--cycles", a.cycles, "lockstep cycles per transport")->capture_default_str();
  all->add_option("--realtime-s", a.realtime_s, "realtime run length")->capture_default_str();
  all->add_option("--out", a.out, "results file")->capture_default_str();
  a.plant = app.add_subcommand("plant", "the plant's cost by drive train (elastic, rigid)");
  a.outputs = app.add_subcommand("outputs", "telemetry and recording cost only");
  a.outputs->add_option("--cycles", a.cycles, "lockstep cycles in all")->capture_default_str();
  a.faults = app.add_subcommand("faults", "the cost of fault injection only");
  a.transports = app.add_subcommand(
      "transports", "the drive channel over ZeroMQ ipc and shm:// (with and without spin)");
  a.transports->add_option("--cycles", a.cycles, "lockstep cycles per transport")
      ->capture_default_str();
  a.transports->add_option("--realtime-s", a.realtime_s, "realtime seconds per transport")
      ->capture_default_str();
  a.transports
      ->add_option("--config", a.transport_config, "the emulator's config (lockstep rounds)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  a.isolation = app.add_subcommand(
      "session", "the lease holder's feedback delay under session load, and memory");
  a.isolation->add_option("--cycles", a.cycles, "lockstep cycles in all")->capture_default_str();
  a.isolation->add_option("--realtime-s", a.realtime_s, "realtime seconds in all")
      ->capture_default_str();
}

// The soak and the sdk examples, and the helper processes the benchmarks start.
void addSoakAndHelpers(CLI::App& app, BenchArgs& a) {
  a.client = app.add_subcommand("session-client", "a session client (used by 'session')");
  a.client->add_option("--endpoint", a.endpoint)->required();
  a.client->add_option("--depth", a.depth, "requests in flight");
  a.client->add_flag("--silent", a.silent, "send --requests and never read");
  a.client->add_option("--requests", a.requests);
  a.soak = app.add_subcommand(
      "soak", "hours of lockstep and minutes of realtime with every client; memory over time");
  a.soak->add_option("--hours", a.soak_opt.lockstep_hours, "lockstep: emulated hours (0: skip)")
      ->capture_default_str();
  a.soak
      ->add_option("--realtime-min", a.soak_opt.realtime_min,
                   "realtime at 1 kHz: minutes (0: skip)")
      ->capture_default_str();
  a.soak->add_option("--program-s", a.soak_opt.program_s, "the hold of one controller run")
      ->capture_default_str();
  a.soak->add_option("--sample-s", a.soak_opt.sample_s, "wall seconds between samples")
      ->capture_default_str();
  a.soak->add_option("--part-mb", a.soak_opt.max_part_mb, "the recording's part size")
      ->capture_default_str();
  a.soak_observer = app.add_subcommand("soak-observer", "observer until SIGTERM (soak)");
  a.soak_observer->add_option("--endpoint", a.endpoint)->required();
  a.poller = app.add_subcommand("soak-poller", "status poller until SIGTERM (soak)");
  a.poller->add_option("--endpoint", a.endpoint)->required();
  a.poller->add_option("--hz", a.hz);
  a.observe = app.add_subcommand("observe", "telemetry observer (used by 'all')");
  a.observe->add_option("--endpoint", a.observe_ep)->required();
  a.sdk = app.add_subcommand("sdk", "the drive SDK's C++ and Python examples, lockstep");
  a.sdk->add_option("--cycles", a.cycles, "cycles in all, per example and transport")
      ->capture_default_str();
  a.pong = app.add_subcommand("pong", "ping-pong echo server (used by 'all')");
  a.pong->add_option("--endpoint", a.endpoint)->required();
  a.pong->add_option("--reply-bytes", a.reply_bytes);
}

// Runs the subcommand given (`all` when none of the others).
int dispatch(const BenchArgs& a) {
  if (*a.pong) return runPong(a.endpoint, a.reply_bytes);
  if (*a.observe) return runObserver(a.observe_ep);
  if (*a.soak_observer) return hil::bench::runSoakObserver(a.endpoint);
  if (*a.poller) return hil::bench::runStatusPoller(a.endpoint, a.hz);
  if (*a.soak) {
    std::printf("%s", hil::bench::soak(a.soak_opt).c_str());
    return 0;
  }
  if (*a.client) return runSessionClient(a.endpoint, a.depth, a.silent, a.requests);
  if (*a.isolation) {
    std::fprintf(stderr, "%s", sessionIsolation(a.cycles, a.realtime_s).c_str());
    return 0;
  }
  if (*a.plant) {
    std::fprintf(stderr, "%s", plantKinds(5000).c_str());
    return 0;
  }
  if (*a.transports) {
    std::fprintf(stderr, "%s%s", lockstepTransports(a.cycles, a.transport_config).c_str(),
                 realtimeTransports(a.realtime_s).c_str());
    return 0;
  }
  if (*a.sdk) {
    std::fprintf(stderr, "%s", sdkExamples(a.cycles).c_str());
    return 0;
  }
  if (*a.faults) {
    std::fprintf(stderr, "%s", faultCost(4000).c_str());
    return 0;
  }
  if (*a.outputs) {
    std::fprintf(stderr, "%s", formatOutputs(outputCost(a.cycles)).c_str());
    return 0;
  }
  return runAll(a.cycles, a.realtime_s, a.out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-bench: speed and memory figures of the vertical slice"};
  app.require_subcommand(1);
  BenchArgs args;
  addMeasurements(app, args);
  addSoakAndHelpers(app, args);
  CLI11_PARSE(app, argc, argv);
  try {
    return dispatch(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-bench: %s\n", e.what());
    return 1;
  }
}
