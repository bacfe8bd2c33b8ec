#include "render/ticks.h"

#include <gtest/gtest.h>

namespace panto::render {
namespace {

TEST(NiceTicks, StepsOfOneTwoFive) {
  const Ticks t = nice_ticks(0.0, 9.3, 6);
  EXPECT_DOUBLE_EQ(t.step, 2.0);
  EXPECT_DOUBLE_EQ(t.lo, 0.0);
  EXPECT_DOUBLE_EQ(t.hi, 10.0);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values[3], 6.0);

  const Ticks f = nice_ticks(117.0, 352.0, 6);  // contact force axis
  EXPECT_DOUBLE_EQ(f.step, 50.0);
  EXPECT_DOUBLE_EQ(f.lo, 100.0);
  EXPECT_DOUBLE_EQ(f.hi, 400.0);
}

TEST(NiceTicks, KeepsRangeWhenAsked) {
  const Ticks t = nice_ticks(0.13, 0.87, 5, false);
  EXPECT_DOUBLE_EQ(t.lo, 0.13);
  EXPECT_DOUBLE_EQ(t.hi, 0.87);
  EXPECT_NEAR(t.values.front(), 0.2, 1e-12);
  EXPECT_NEAR(t.values.back(), 0.8, 1e-12);
}

TEST(NiceTicks, DegenerateRangeIsWidened) {
  const Ticks t = nice_ticks(5.0, 5.0);
  EXPECT_LT(t.lo, 5.0);
  EXPECT_GT(t.hi, 5.0);
}

TEST(LogTicks, OnePerDecade) {
  const Ticks t = log_ticks(3e-4, 20.0);
  EXPECT_DOUBLE_EQ(t.lo, 1e-4);
  EXPECT_DOUBLE_EQ(t.hi, 100.0);
  EXPECT_EQ(t.values.size(), 7u);
}

TEST(FormatTick, DecimalsFollowTheStep) {
  EXPECT_EQ(format_tick(150.0, 50.0), "150");
  EXPECT_EQ(format_tick(0.2, 0.1), "0.2");
  EXPECT_EQ(format_tick(0.05, 0.05), "0.05");
  EXPECT_EQ(format_tick(-0.0, 0.5), "0.0");
  EXPECT_EQ(format_tick(2e-5, 1e-5), "2e-05");
}

}  // namespace
}  // namespace panto::render
