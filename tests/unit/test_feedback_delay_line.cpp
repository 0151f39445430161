// The sensor latency on its own: whole periods, never overtaken.
#include <gtest/gtest.h>

#include "hil/emu/sensors/feedback_delay_line.h"

namespace hil::emu {
namespace {

TEST(FeedbackDelayLine, AFrameIsDelayedByWholePeriodsAndNeverOvertaken) {
  FeedbackDelayLine line;
  DriveFeedbackFrame f;
  std::vector<uint64_t> sent;
  const int delays[] = {0, 0, 2, 2, 2, 0, 5, 1, 0};
  for (uint64_t k = 0; k < 9; ++k) {
    f.sequence = k;
    sent.push_back(line.push(f, delays[k]).sequence);
  }
  EXPECT_EQ(sent, (std::vector<uint64_t>{0, 1, 1, 1, 2, 5, 5, 6, 8}));
  line.restart();
  f.sequence = 100;
  EXPECT_EQ(line.push(f, 3).sequence, 100u) << "nothing of an earlier session";
}

}  // namespace
}  // namespace hil::emu
