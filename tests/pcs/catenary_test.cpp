#include "pcs/catenary.h"

#include <gtest/gtest.h>

#include <cmath>

namespace panto::pcs {
namespace {

TEST(Catenary, StiffnessAtHandComputedPoints) {
  StiffnessFunction k;  // paper Eq. 8 constants, L = 50 m, L1 = 8 m
  // x = 0: every cosine is 1: k0 (1 + 0.467 + 0.083 + 0.260 − 0.280 − 0.336) = 1.194 k0.
  EXPECT_NEAR(k.at(0), 82300 * 1.194, 1e-9);
  // x = 25 m: cos(π) = −1, cos(2π·25/8) = cos(6.25π) = cos(π/4), cos(π/2) = 0:
  // 1 − 0.467 + 0.083/√2 + 0.260 − 0 − 0.336/2.
  EXPECT_NEAR(k.at(25), 82300 * (1 - 0.467 + 0.083 / std::sqrt(2.0) + 0.260 - 0.168), 1e-9);
  // The pattern repeats every lcm(50, 8) = 200 m, not every span.
  EXPECT_NEAR(k.at(13.7), k.at(213.7), 1e-8);
  EXPECT_GT(std::abs(k.at(13.7) - k.at(63.7)), 1.0);
  EXPECT_DOUBLE_EQ(common_period_m({50, 8}), 200);
  EXPECT_DOUBLE_EQ(common_period_m({54, 6.75}), 54);
}

TEST(Catenary, WireShapeAtHandComputedPoints) {
  ContactWireShape w;
  w.span_m = 54;
  w.dropper_positions_m = ContactWireShape::uniform_droppers(54, 6.75);
  ASSERT_EQ(w.dropper_positions_m.size(), 7u);
  EXPECT_DOUBLE_EQ(w.dropper_positions_m.front(), 6.75);
  // y = 0 at supports and droppers.
  EXPECT_NEAR(w.height_m(0), 0, 1e-15);
  EXPECT_NEAR(w.height_m(13.5), 0, 1e-15);
  EXPECT_NEAR(w.height_m(54), 0, 1e-15);
  // Mid-bay sag ρ g (Δ/2)² / (2T) = 1.33 · 9.80665 · 3.375² / 40000 = 3.714 mm (below).
  const double sag = 1.33 * 9.80665 * 3.375 * 3.375 / (2 * 20000);
  EXPECT_NEAR(w.height_m(3.375), -sag, 1e-15);
  EXPECT_NEAR(w.height_m(54 + 20.25 + 3.375), -sag, 1e-12);  // next span, bay 3
  EXPECT_NEAR(w.min_height_m(), -sag, 1e-15);
  // x = 1 m in the first bay: ρ g · 1 · (1 − 6.75) / (2T).
  EXPECT_NEAR(w.height_m(1.0), 1.33 * 9.80665 * 1.0 * (1.0 - 6.75) / 40000, 1e-15);
}

}  // namespace
}  // namespace panto::pcs
