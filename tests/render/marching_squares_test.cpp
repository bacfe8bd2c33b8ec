#include "render/marching_squares.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lamb_oseen.h"

namespace panto::render {
namespace {

// The Q = 0 iso-line of a Lamb–Oseen vortex is the circle of maximum swirl velocity,
// r0 ≈ 1.1209 r_c. Q comes from finite differences of the sampled velocity on a smoothly
// distorted grid, so the line is expected within one cell of r0 (second-order differences
// and linear interpolation along cell edges), with the vortex centre off the nodes.
TEST(MarchingSquares, LambOseenQZeroLineRadiusWithinOneCell) {
  const test::LambOseen vortex{2.0, 0.1, 0.013, -0.021};
  const double r0 = vortex.q_zero_radius();
  EXPECT_NEAR(r0 / vortex.core_radius_m, 1.12091, 1e-4);  // Saffman §3.3

  constexpr int kNodes = 121;
  Block2D b = make_cartesian_block("bg", -0.3, 0.3, -0.3, 0.3, kNodes, kNodes);
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    const double x = b.x_m[k], y = b.y_m[k];
    b.x_m[k] = x + 0.01 * std::sin(M_PI * x / 0.3) * std::cos(M_PI * y / 0.6);
    b.y_m[k] = y + 0.008 * std::sin(M_PI * y / 0.3);
  }
  vortex.fill(b);
  add_derived_fields(b);
  const double cell_m = 0.6 / (kNodes - 1);
  const auto segments = iso_lines(b, b.field("q_criterion_1ps2").values, 0.0);
  ASSERT_GT(segments.size(), 50u);
  double mean_r = 0.0, worst = 0.0;
  for (const Segment2D& s : segments)
    for (const auto& p : {s.a_m, s.b_m}) {
      const double r = std::hypot(p.x() - vortex.x0_m, p.y() - vortex.y0_m);
      mean_r += r;
      worst = std::max(worst, std::abs(r - r0));
    }
  mean_r /= 2.0 * double(segments.size());
  EXPECT_LT(worst, cell_m);
  EXPECT_NEAR(mean_r, r0, 0.1 * cell_m);
}

TEST(MarchingSquares, LinearFieldGivesExactStraightLineAndSkipsHoles) {
  Block2D b = make_cartesian_block("b", 0, 1, 0, 1, 11, 11);
  std::vector<double> f;
  for (std::size_t k = 0; k < b.x_m.size(); ++k) f.push_back(b.x_m[k] + 2 * b.y_m[k]);
  auto segments = iso_lines(b, f, 1.23);
  ASSERT_FALSE(segments.empty());
  for (const Segment2D& s : segments) {
    EXPECT_NEAR(s.a_m.x() + 2 * s.a_m.y(), 1.23, 1e-12);
    EXPECT_NEAR(s.b_m.x() + 2 * s.b_m.y(), 1.23, 1e-12);
  }
  b.cell_type.assign(static_cast<std::size_t>(b.cells()), CellType::kHole);
  EXPECT_TRUE(iso_lines(b, f, 1.23).empty());
}

// Saddle cell: corners above the level at (0,0) and (1,1). With a centre value above the
// level the two lines cut off the corners below it.
TEST(MarchingSquares, SaddleResolvedByCentreValue) {
  Block2D b = make_cartesian_block("b", 0, 1, 0, 1, 2, 2);
  const std::vector<double> f = {1.0, -0.5, -0.5, 1.0};  // nodes (0,0), (1,0), (0,1), (1,1)
  const auto s = iso_lines(b, f, 0.0);
  ASSERT_EQ(s.size(), 2u);
  for (const Segment2D& seg : s) {
    const Eigen::Vector2d mid = 0.5 * (seg.a_m + seg.b_m);
    // Each line sits near a "below" corner, (1,0) or (0,1).
    const double d = std::min((mid - Eigen::Vector2d(1, 0)).norm(), (mid - Eigen::Vector2d(0, 1)).norm());
    EXPECT_LT(d, 0.5);
  }
}

}  // namespace
}  // namespace panto::render
