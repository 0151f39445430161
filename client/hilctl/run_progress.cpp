#include "hilctl/run_progress.h"

#include <algorithm>
#include <fstream>
#include <regex>

namespace hil::client {

std::string progressText(const RunLabel& label, double fraction, std::optional<double> left_s) {
  char buf[256];
  std::string who = label.index > 0 ? "case " + std::to_string(label.index) + " of " +
                                          std::to_string(label.count) + ", " + label.controller
                                    : label.controller;
  const int n = std::snprintf(buf, sizeof buf, "hilctl: %s: %3.0f %% of the path", who.c_str(),
                              std::clamp(fraction, 0.0, 1.0) * 100.0);
  std::string text(buf, static_cast<size_t>(std::max(0, std::min(n, int{sizeof buf} - 1))));
  if (left_s) {
    std::snprintf(buf, sizeof buf, ", %.1f s left", std::max(0.0, *left_s));
    text += buf;
  }
  return text;
}

std::optional<uint64_t> programCycles(const std::string& controller_log) {
  std::ifstream in(controller_log);
  static const std::regex line(R"(hil-controller: program of (\d+) cycles)");
  std::smatch m;
  for (std::string s; std::getline(in, s);) {
    if (std::regex_search(s, m, line)) return std::stoull(m[1].str());
  }
  return std::nullopt;
}

RunProgress::RunProgress(RunLabel label, std::FILE* out, bool redraw)
    : label_(std::move(label)), out_(out), redraw_(redraw) {}

void RunProgress::update(uint64_t done, uint64_t total, Clock::time_point now) {
  if (total == 0) return;
  done = std::min(done, total);
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  if (!first_ && done > 0) {
    first_ = now;
    first_done_ = done;
  }
  std::optional<double> left_s;
  if (first_ && done > first_done_) {
    // The rate since the first cycle seen: the wall time per cycle, times those to go.
    const double elapsed_s = std::chrono::duration<double>(now - *first_).count();
    left_s =
        elapsed_s / static_cast<double>(done - first_done_) * static_cast<double>(total - done);
  }
  if (redraw_) {
    if (drawn_ && now - last_print_ < std::chrono::milliseconds(250) && done < total) return;
    std::fprintf(out_, "\r%s\x1b[K", progressText(label_, fraction, left_s).c_str());
  } else {
    const int quarter = static_cast<int>(fraction * 4.0);
    if (quarter <= quarter_) return;
    quarter_ = quarter;
    std::fprintf(out_, "%s\n", progressText(label_, fraction, left_s).c_str());
  }
  std::fflush(out_);
  last_print_ = now;
  drawn_ = true;
}

void RunProgress::finish() {
  if (redraw_ && drawn_) std::fputc('\n', out_);
  drawn_ = false;
}

}  // namespace hil::client
