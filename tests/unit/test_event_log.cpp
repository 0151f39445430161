// The daemon's event log: one line per event with its subject, at most N lines per kind
// and second, the rest counted in one "(k more suppressed)" line after the second.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "hil/drive/event_log.h"

namespace hil::drive {
namespace {

constexpr int64_t kSecondNs = 1'000'000'000;

// What `log.flush` writes at `now_ns`.
std::string flushed(EventLog& log, int64_t now_ns) {
  std::FILE* f = std::tmpfile();
  log.flush(f, now_ns);
  std::string text(static_cast<size_t>(std::ftell(f)), '\0');
  std::rewind(f);
  const size_t n = std::fread(text.data(), 1, text.size(), f);
  std::fclose(f);
  text.resize(n);
  return text;
}

size_t lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(EventLog, EachEventIsOneLineNamingItsSubject) {
  EventLog log;
  log.post(EventKind::kLeaseGranted, 0, "ctl-a");
  log.post(EventKind::kFaultLatched, 42, {}, 0x10);
  log.post(EventKind::kLeaseReleased, 100, "ctl-a");
  const std::string text = flushed(log, kSecondNs);
  EXPECT_EQ(lines(text), 3u) << text;
  EXPECT_NE(text.find("lease granted: controller 'ctl-a' (step 0)"), std::string::npos) << text;
  EXPECT_NE(text.find("fault latched: fault word 0x00000010 (step 42)"), std::string::npos) << text;
  EXPECT_NE(text.find("lease released: controller 'ctl-a'"), std::string::npos) << text;
  EXPECT_FALSE(log.pending());
}

TEST(EventLog, MoreThanTheRateOfOneKindIsSuppressedAndCountedAfterTheSecond) {
  EventLog log(2);
  for (int i = 0; i < 5; ++i) log.post(EventKind::kWatchdog, i, "ctl");
  log.post(EventKind::kScenario, 5, "reset");
  const std::string first = flushed(log, kSecondNs);
  EXPECT_EQ(lines(first), 3u) << first;  // two watchdog lines and the scenario's
  EXPECT_EQ(first.find("suppressed"), std::string::npos) << first;
  EXPECT_EQ(flushed(log, kSecondNs + kSecondNs / 2), "");  // the second is not over
  const std::string later = flushed(log, 2 * kSecondNs);
  EXPECT_NE(later.find("(3 more 'watchdog tripped' lines suppressed)"), std::string::npos) << later;
  log.post(EventKind::kWatchdog, 9, "ctl");
  EXPECT_EQ(lines(flushed(log, 2 * kSecondNs)), 1u);  // a new second, a fresh quota
}

TEST(EventLog, ALongSubjectIsCutNotOverrun) {
  EventLog log;
  log.post(EventKind::kLeaseGranted, 0, std::string(500, 'x'));
  const std::string text = flushed(log, kSecondNs);
  EXPECT_EQ(lines(text), 1u);
  EXPECT_NE(text.find(std::string(95, 'x') + "'"), std::string::npos) << text;
}

TEST(EventLog, TheLastEventsStayNumberedForTheSessionChannelEvenWhenTheirLinesWereSuppressed) {
  EventLog log(1);
  std::array<NumberedEvent, EventLog::kHistory> out;
  EXPECT_EQ(log.since(0, out), 0u);
  EXPECT_EQ(log.lastSequence(), 0u);
  for (uint64_t i = 0; i < 3; ++i) log.post(EventKind::kWatchdog, 10 + i, "ctl-a");
  (void)flushed(log, kSecondNs);  // one line printed, two suppressed: all three are held
  ASSERT_EQ(log.since(0, out), 3u);
  EXPECT_EQ(out[0].sequence, 1u);
  EXPECT_EQ(out[2].sequence, 3u);
  EXPECT_EQ(out[2].record.step, 12u);
  ASSERT_EQ(log.since(2, out), 1u);
  EXPECT_EQ(out[0].sequence, 3u);
  EXPECT_EQ(log.since(3, out), 0u);
  std::array<char, 96> text{};
  formatEvent(out[0].record, text);
  EXPECT_STREQ(text.data(), "watchdog tripped: controller 'ctl-a' (step 12)");
}

TEST(EventLog, OnlyTheLastSixtyFourAreHeldAndANarrowBufferTakesTheOldestFirst) {
  EventLog log;
  for (uint64_t i = 1; i <= 100; ++i) log.post(EventKind::kScenario, i, "reset");
  std::array<NumberedEvent, EventLog::kHistory> out;
  ASSERT_EQ(log.since(0, out), EventLog::kHistory);
  EXPECT_EQ(out.front().sequence, 100 - EventLog::kHistory + 1);  // 37: the oldest held
  EXPECT_EQ(out.back().sequence, 100u);
  EXPECT_EQ(out.back().record.step, 100u);
  std::array<NumberedEvent, 2> two;
  ASSERT_EQ(log.since(90, two), 2u);
  EXPECT_EQ(two[0].sequence, 91u);
  EXPECT_EQ(two[1].sequence, 92u);
  EXPECT_EQ(log.lastSequence(), 100u);
}

}  // namespace
}  // namespace hil::drive
