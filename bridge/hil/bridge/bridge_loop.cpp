#include "hil/bridge/bridge_loop.h"

#include <cstdio>

#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_channel.h"
#include "hil/drive/event_log.h"
#include "hil/drive/loop_clock.h"
#include "hil/net/ipc_socket_files.h"

namespace hil::bridge {
namespace {

class Bridge {
 public:
  Bridge(const BridgeConfig& config, IoBackend& io, const BridgeOptions& opt,
         std::atomic<bool>& stop)
      : config_(config),
        stop_(stop),
        access_(net::makeServerAccess(ctx_, opt.access, refused_, "hil-bridge")),
        drive_(config, io),
        channel_(ctx_, opt.drive_endpoint, drive_, access_.security, "bridge") {
    files_.bound(opt.drive_endpoint);
    channel_.server.setEventLog(&events_);
    if (access_.zap && channel_.zmqSocket()) access_.zap->watch(*channel_.zmqSocket(), "drive");
    channel_.setReceiveTimeout(std::chrono::milliseconds(10));
    std::fprintf(stderr, "hil-bridge: %s, %zu joints, %s, %.3f ms period, drive %s\n",
                 io.describe().c_str(), config.joints.size(),
                 config.timing_mode == TimingMode::kLockstep ? "lockstep" : "realtime",
                 static_cast<double>(config.control_period_ns) * 1e-6, opt.drive_endpoint.c_str());
    if (opt.realtime_priority && config.timing_mode == TimingMode::kRealtime) {
      (void)drive::raiseLoopPriority("hil-bridge");
    }
  }

  int run() {
    if (config_.timing_mode == TimingMode::kLockstep) {
      runLockstep();
    } else {
      runRealtime();
    }
    drive_.safeState();  // before anything else: outputs 0 V, enable off, brakes on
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
        channel_.server.drain(true);
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
      logEvents();
    }
  }

  void runRealtime() {
    const int64_t period = config_.control_period_ns;
    int64_t deadline = drive::monotonicNs() + period;
    while (!stop_.load(std::memory_order_relaxed)) {
      if (!drive::sleepUntil(deadline, &stop_)) return;
      const int64_t now = drive::monotonicNs();
      if (now >= deadline + period) ++late_periods_;
      channel_.server.drain();
      drive_.advance();
      channel_.server.publishFeedback();
      logEvents();
      deadline += period;
      // After a long stall, start the clock again rather than run a burst of periods.
      if (now > deadline + 100 * period) deadline = now + period;
    }
  }

  void logEvents() {
    const uint32_t word = drive_.faultWord();
    if (word != fault_word_) {
      const auto kind = (word & ~fault_word_) != 0 ? drive::EventKind::kFaultLatched
                                                   : drive::EventKind::kFaultReset;
      events_.post(kind, drive_.periodCount(), {}, word);
      fault_word_ = word;
    }
    if (events_.pending()) events_.flush(stderr, drive::monotonicNs());
  }

  const BridgeConfig& config_;
  std::atomic<bool>& stop_;
  zmq::context_t ctx_{1};
  std::atomic<uint64_t> refused_{0};
  net::ServerAccess access_;  // the ZAP handler before any socket binds
  drive::EventLog events_{5, "hil-bridge"};
  HardwareDrive drive_;
  drive::DriveChannel channel_;  // ZeroMQ or shm://, by the endpoint
  net::IpcSocketFiles files_;
  uint64_t late_periods_ = 0;
  uint32_t fault_word_ = 0;
};

}  // namespace

int runBridge(const BridgeConfig& config, IoBackend& io, const BridgeOptions& opt,
              std::atomic<bool>& stop) {
  net::checkServerAccess(opt.access, {opt.drive_endpoint});
  net::IpcSocketFiles::claim({opt.drive_endpoint});
  Bridge bridge(config, io, opt, stop);
  return bridge.run();
}

}  // namespace hil::bridge
