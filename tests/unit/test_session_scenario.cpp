// What the session sets around the arm: a payload within its range, a wrench on a link
// the arm has, from now on at the earliest, applied as a zero-order hold; each refusal
// typed and the scenario unchanged.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/emu/server/session_scenario.h"

namespace hil::emu {
namespace {

TEST(SessionScenario, APayloadOutsideItsRangeIsRefusedAndTheStateKeepsItsOwn) {
  PlantState s;
  WireError e;
  ASSERT_TRUE(SessionScenario::setPayload(2.2, s, e)) << e.message;
  EXPECT_EQ(s.payload_kg, 2.2);
  for (double bad : {-0.1, SessionScenario::kMaxPayloadKg + 1.0, std::nan("")}) {
    EXPECT_FALSE(SessionScenario::setPayload(bad, s, e)) << bad;
    EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
    EXPECT_EQ(s.payload_kg, 2.2);
  }
}

TEST(SessionScenario, AWrenchActsOnALinkTheArmHasFromNowOnAtTheEarliest) {
  SessionScenario scenario(2);
  WrenchProfile w;
  w.shape = WrenchProfile::Shape::kConstant;
  w.force_n = {0.0, 0.0, -5.0};
  w.link = 2;  // a third link on a 2-link arm
  WireError e;
  EXPECT_FALSE(scenario.setWrench(w, 0, e));
  EXPECT_EQ(e.code, ErrorCode::kOutOfRange);
  w.link = 1;
  w.point_in_link = {0.1, 0.0, 0.0};
  w.start_ns = 1'000'000;
  ASSERT_TRUE(scenario.setWrench(w, 5'000'000, e)) << e.message;
  EXPECT_EQ(scenario.wrench().start_ns, 5'000'000) << "a start in the past starts now";
  PlantInput in;
  scenario.applyForce(6'000'000, in);
  EXPECT_EQ(in.flange_force[2], -5.0);
  EXPECT_EQ(in.force_link, 1);
  EXPECT_EQ(in.force_point[0], 0.1);
  scenario.clearWrench();
  scenario.applyForce(6'000'000, in);
  EXPECT_EQ(in.flange_force[2], 0.0);
  EXPECT_EQ(in.force_link, -1);
}

}  // namespace
}  // namespace hil::emu
