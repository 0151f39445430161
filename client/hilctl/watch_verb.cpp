// hilctl watch: the daemon's status, the flange, the fault word and the event log,
// redrawn a few times a second until Ctrl-C (or --count frames). Against hil-bridge too:
// it has no ground truth, so none is asked for.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "hil/util/child_process.h"
#include "hilctl/session_verbs.h"
#include "hilctl/watch_frame.h"

namespace hil::client {
namespace {

using Clock = std::chrono::steady_clock;

// One frame; `last_event` carries the newest event seen from frame to frame.
WatchFrame poll(session::SessionClient& session, std::optional<ServerEvent>& last_event) {
  WatchFrame f;
  f.status = session.status();
  if (f.status.server_kind != ServerKind::kBridge) {
    TruthPage page = session.groundTruth(false, 0, 1);
    if (!page.samples.empty()) f.truth = std::move(page.samples.back());
  }
  EventPage events = session.events(last_event ? last_event->sequence : 0);
  f.new_events = std::move(events.events);
  if (!f.new_events.empty()) last_event = f.new_events.back();
  f.last_event = last_event;
  return f;
}

// Sleeps until `until` in short slices; false as soon as a stop signal has come.
bool sleepUnlessStopped(Clock::time_point until) {
  while (Clock::now() < until) {
    if (stopSignal() != 0) return false;
    std::this_thread::sleep_for(
        std::min<Clock::duration>(until - Clock::now(), std::chrono::milliseconds(20)));
  }
  return stopSignal() == 0;
}

class WatchVerb : public Verb {
 public:
  const char* name() const override { return "watch"; }
  const char* help() const override {
    return "show a daemon's (hil-emulator, hil-bridge) lease, clock, watchdog, fault word, flange "
           "and events live (until Ctrl-C)";
  }
  void options(CLI::App& s) override {
    s.add_option("--rate", rate_hz_, "frames per second")
        ->check(CLI::Range(0.1, 50.0))
        ->capture_default_str();
    s.add_option("--count", count_, "stop after this many frames (0: until Ctrl-C)")
        ->check(CLI::NonNegativeNumber);
    s.footer(
        "On a terminal the block is redrawn in place; otherwise (a pipe, a file) each frame is "
        "one line. Exit codes: 0 after --count frames or at Ctrl-C; 1 when the daemon does "
        "not answer.");
  }
  int run(const GlobalOptions& g) override {
    DaemonLink d(g);
    const bool tty = isatty(STDOUT_FILENO) != 0;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
    Clock::time_point next = Clock::now();
    for (int frame = 0; count_ == 0 || frame < count_; ++frame) {
      if (frame > 0 && !sleepUnlessStopped(next)) return 0;
      next += period;
      WatchFrame f;
      try {
        f = poll(*d, last_event_);
      } catch (const std::exception& e) {
        if (stopSignal() != 0) return 0;  // Ctrl-C within a request
        if (dynamic_cast<const session::SessionTimeout*>(&e) == nullptr) throw;
        throw std::runtime_error("watch: no daemon answers on " + g.endpoint + ": " + e.what());
      }
      show(f, tty);
    }
    return 0;
  }

 private:
  // A terminal: back to the block's first line, clear below, draw it again.
  void show(const WatchFrame& f, bool tty) {
    if (!tty) {
      std::printf("%s\n", watchLine(f).c_str());
    } else {
      const std::string block = watchBlock(f);
      if (shown_lines_ > 0) std::printf("\x1b[%dF\x1b[J", shown_lines_);
      std::fputs(block.c_str(), stdout);
      shown_lines_ = static_cast<int>(std::count(block.begin(), block.end(), '\n'));
    }
    std::fflush(stdout);
  }

  double rate_hz_ = 4.0;
  int count_ = 0;
  int shown_lines_ = 0;
  std::optional<ServerEvent> last_event_;
};

}  // namespace

std::unique_ptr<Verb> watchVerb() {
  return std::make_unique<WatchVerb>();
}

}  // namespace hil::client
