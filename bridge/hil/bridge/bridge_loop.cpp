#include "hil/bridge/bridge_loop.h"

#include <cstdio>

#include "hil/bridge/bridge_cycle.h"
#include "hil/bridge/bridge_session.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_channel.h"
#include "hil/drive/event_log.h"
#include "hil/drive/loop_clock.h"
#include "hil/net/ipc_socket_files.h"
#include "hil/session/session_channel.h"

namespace hil::bridge {
namespace {

std::string sessionEndpoint(const BridgeConfig& config, const BridgeOptions& opt) {
  return opt.session_endpoint.empty() ? config.session_endpoint : opt.session_endpoint;
}

class Bridge {
 public:
  Bridge(const BridgeConfig& config, IoBackend& io, const BridgeOptions& opt,
         std::atomic<bool>& stop)
      : config_(config),
        stop_(stop),
        access_(net::makeServerAccess(ctx_, opt.access, stats_.auth_refused, "hil-bridge")),
        drive_(config, io),
        channel_(ctx_, opt.drive_endpoint, drive_, access_.security, "bridge"),
        session_(ctx_, sessionEndpoint(config, opt), access_.security, "hil-bridge"),
        service_(config, drive_, channel_.server, events_, stats_, session_.counters()),
        cycle_(channel_.server, drive_, session_, events_, stderr) {
    stats_.drive_endpoint = opt.drive_endpoint;
    files_.bound(opt.drive_endpoint);
    files_.bound(sessionEndpoint(config, opt));
    channel_.server.setEventLog(&events_);
    if (access_.zap && channel_.zmqSocket()) access_.zap->watch(*channel_.zmqSocket(), "drive");
    if (access_.zap) access_.zap->watch(session_.socket(), "session");
    channel_.setReceiveTimeout(std::chrono::milliseconds(10));
    session_.start(service_);  // after the monitors: the socket is the session thread's
    std::fprintf(stderr, "hil-bridge: %s, %zu joints, %s, %.3f ms period, drive %s, session %s\n",
                 io.describe().c_str(), config.joints.size(),
                 config.timing_mode == TimingMode::kLockstep ? "lockstep" : "realtime",
                 static_cast<double>(config.control_period_ns) * 1e-6, opt.drive_endpoint.c_str(),
                 sessionEndpoint(config, opt).c_str());
    if (opt.realtime_priority && config.timing_mode == TimingMode::kRealtime) {
      (void)drive::raiseLoopPriority("hil-bridge");
    }
  }

  ~Bridge() { session_.stop(); }  // its thread calls service_, which goes first

  int run() {
    if (config_.timing_mode == TimingMode::kLockstep) {
      runLockstep();
    } else {
      runRealtime();
    }
    drive_.safeState();  // before anything else: outputs 0 V, enable off, brakes on
    session_.stop();
    events_.flush(stderr, drive::monotonicNs());
    std::fprintf(stderr, "hil-bridge: stopped after %llu periods, outputs safe\n",
                 static_cast<unsigned long long>(drive_.periodCount()));
    files_.removeOwn();
    return 0;
  }

 private:
  void runLockstep() {
    while (!stop_.load(std::memory_order_relaxed)) {
      try {
        waitLockstep();
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
      session_.serveWaiting();  // at most one request between two periods
      cycle_.logEvents();
    }
  }

  void runRealtime() {
    const int64_t period = config_.control_period_ns;
    int64_t deadline = drive::monotonicNs() + period;
    while (!stop_.load(std::memory_order_relaxed)) {
      if (!drive::sleepUntil(deadline, &stop_)) return;
      const int64_t now = drive::monotonicNs();
      if (now >= deadline + period) ++stats_.late_periods;
      cycle_.period(deadline + period * 6 / 10);  // session requests up to 60 % of it
      deadline += period;
      // After a long stall, start the clock again rather than run a burst of periods.
      if (now > deadline + 100 * period) deadline = now + period;
    }
  }

  // A blocking receive while a controller holds the lease (the fast path); without one, a
  // poll over the drive socket and the session channel, whichever comes first.
  void waitLockstep() {
    if (channel_.server.connected()) {
      channel_.server.drain(true);
      return;
    }
    zmq::pollitem_t items[] = {channel_.pollItem(), {nullptr, session_.wakeFd(), ZMQ_POLLIN, 0}};
    zmq::poll(items, 2, std::chrono::milliseconds(10));
    channel_.server.drain(false);
  }

  const BridgeConfig& config_;
  std::atomic<bool>& stop_;
  zmq::context_t ctx_{1};
  BridgeLoopStats stats_;
  net::ServerAccess access_;  // the ZAP handler before any socket binds
  drive::EventLog events_{5, "hil-bridge"};
  HardwareDrive drive_;
  drive::DriveChannel channel_;  // ZeroMQ or shm://, by the endpoint
  session::SessionChannel session_;
  BridgeSession service_;
  BridgeCycle cycle_;
  net::IpcSocketFiles files_;
};

}  // namespace

int runBridge(const BridgeConfig& config, IoBackend& io, const BridgeOptions& opt,
              std::atomic<bool>& stop) {
  const std::string session = sessionEndpoint(config, opt);
  net::checkServerAccess(opt.access, {opt.drive_endpoint, session});
  net::IpcSocketFiles::claim({opt.drive_endpoint, session});
  Bridge bridge(config, io, opt, stop);
  return bridge.run();
}

}  // namespace hil::bridge
