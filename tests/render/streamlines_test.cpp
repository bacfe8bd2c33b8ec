#include "render/streamlines.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace panto::render {
namespace {

Grid2D uniform_flow_grid(double u_mps, double v_mps, bool curvilinear) {
  Block2D b = make_cartesian_block("bg", 0, 2, 0, 1, 41, 21);
  if (curvilinear)
    for (std::size_t k = 0; k < b.x_m.size(); ++k) {
      const double x = b.x_m[k], y = b.y_m[k];
      b.x_m[k] = x + 0.02 * std::sin(M_PI * x) * std::sin(M_PI * y);
      b.y_m[k] = y + 0.015 * std::sin(M_PI * x) * std::sin(2 * M_PI * y);
    }
  b.fields = {{"u_mps", FieldLocation::kNode, std::vector<double>(b.x_m.size(), u_mps)},
              {"v_mps", FieldLocation::kNode, std::vector<double>(b.x_m.size(), v_mps)}};
  Grid2D g;
  g.blocks.push_back(b);
  return g;
}

// A uniform flow is reproduced exactly by bilinear interpolation, so every streamline is the
// straight line through its seed along (u, v), to rounding, and stops at the domain edge.
TEST(Streamlines, UniformFlowGivesStraightLines) {
  const Grid2D g = uniform_flow_grid(3.0, 1.0, true);
  const Eigen::Vector2d dir = Eigen::Vector2d(3.0, 1.0).normalized();
  const auto lines = trace_streamlines(g, seeds_on_line({0.5, 0.1}, {1.5, 0.8}, 7));
  ASSERT_EQ(lines.size(), 7u);
  for (const Streamline2D& line : lines) {
    ASSERT_GT(line.points_m.size(), 5u);
    const Eigen::Vector2d p0 = line.points_m.front();
    for (const auto& p : line.points_m) {
      const Eigen::Vector2d d = p - p0;
      EXPECT_NEAR(d.x() * dir.y() - d.y() * dir.x(), 0.0, 1e-9);
    }
    EXPECT_EQ(line.stop_downstream, StreamlineStop::kLeftGrid);
    EXPECT_EQ(line.stop_upstream, StreamlineStop::kLeftGrid);
  }
  // A line through the middle ends within the minimum step (1e-3 cell) of the outflow edge
  // x = 2 or the top y = 1, whichever it meets first.
  const auto& end = lines[3].points_m.back();
  EXPECT_LT(std::min(std::abs(end.x() - 2.0), std::abs(end.y() - 1.0)), 2e-3 * 0.05);
}

// Solid-body rotation: streamlines are circles; after one revolution the line closes on
// itself. The step-doubling tolerance (1e-3 cell per step) bounds the radius drift.
TEST(Streamlines, SolidBodyRotationClosesCircles) {
  Block2D b = make_cartesian_block("bg", -1, 1, -1, 1, 41, 41);
  Field2D u{"u_mps", FieldLocation::kNode, {}}, v{"v_mps", FieldLocation::kNode, {}};
  for (std::size_t k = 0; k < b.x_m.size(); ++k) {
    u.values.push_back(-b.y_m[k]);
    v.values.push_back(b.x_m[k]);
  }
  b.fields = {u, v};
  Grid2D g;
  g.blocks.push_back(b);
  StreamlineOptions opt;
  opt.both_directions = false;
  const double r = 0.6;
  opt.max_length_m = 2 * M_PI * r;
  const auto lines = trace_streamlines(g, {Eigen::Vector2d(r, 0.0)}, opt);
  ASSERT_EQ(lines.size(), 1u);
  for (const auto& p : lines[0].points_m) EXPECT_NEAR(p.norm(), r, 1e-4);
  EXPECT_LT((lines[0].points_m.back() - lines[0].points_m.front()).norm(), 0.1);
  EXPECT_EQ(lines[0].stop_downstream, StreamlineStop::kMaxLength);
}

TEST(Streamlines, StopAtHolesAndPassThroughAnOversetBlock) {
  Grid2D g = uniform_flow_grid(1.0, 0.0, false);
  Block2D& bg = g.blocks[0];
  bg.cell_type.assign(static_cast<std::size_t>(bg.cells()), CellType::kField);
  for (int cj = 0; cj < bg.nj - 1; ++cj)
    for (int ci = 0; ci < bg.ni - 1; ++ci)
      if (ci >= 16 && ci < 24 && cj >= 6 && cj < 14) bg.cell_type[bg.cell(ci, cj)] = CellType::kHole;
  // Hole spans x ∈ [0.8, 1.2], y ∈ [0.3, 0.7].
  auto lines = trace_streamlines(g, {Eigen::Vector2d(0.2, 0.5), Eigen::Vector2d(0.2, 0.1)});
  EXPECT_EQ(lines[0].stop_downstream, StreamlineStop::kHole);
  EXPECT_NEAR(lines[0].points_m.back().x(), 0.8, 1e-3 * 0.05 * 2);
  EXPECT_EQ(lines[1].stop_downstream, StreamlineStop::kLeftGrid);

  // A component block over the hole carries the flow through it.
  Block2D comp = make_cartesian_block("component", 0.7, 1.3, 0.2, 0.8, 13, 13);
  comp.fields = {{"u_mps", FieldLocation::kNode, std::vector<double>(comp.x_m.size(), 1.0)},
                 {"v_mps", FieldLocation::kNode, std::vector<double>(comp.x_m.size(), 0.0)}};
  g.blocks.push_back(comp);
  lines = trace_streamlines(g, {Eigen::Vector2d(0.2, 0.5)});
  EXPECT_EQ(lines[0].stop_downstream, StreamlineStop::kLeftGrid);
  EXPECT_NEAR(lines[0].points_m.back().x(), 2.0, 1e-3);
}

TEST(Streamlines, SeedOutsideGivesEmptyLine) {
  const Grid2D g = uniform_flow_grid(1.0, 0.0, false);
  const auto lines = trace_streamlines(g, {Eigen::Vector2d(5.0, 5.0)});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].points_m.empty());
  EXPECT_EQ(lines[0].stop_downstream, StreamlineStop::kSeedOutside);
}

// 3D: uniform flow on a uniform grid, straight lines to the faces.
TEST(Streamlines, Uniform3DFlowGivesStraightLines) {
  UniformGrid3D g = make_uniform_grid({0, 0, 0}, {1, 1, 1}, 9, 9, 9);
  g.set_field({"u_mps", std::vector<float>(g.nodes(), 1.0f)});
  g.set_field({"v_mps", std::vector<float>(g.nodes(), 0.5f)});
  g.set_field({"w_mps", std::vector<float>(g.nodes(), 0.25f)});
  const auto lines = trace_streamlines(g, seeds_on_line_3d({0.2, 0.2, 0.2}, {0.3, 0.6, 0.4}, 3));
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 0.5, 0.25).normalized();
  for (const auto& line : lines) {
    ASSERT_GT(line.points_m.size(), 3u);
    for (const auto& p : line.points_m) EXPECT_LT((p - line.points_m.front()).cross(dir).norm(), 1e-6);
    EXPECT_EQ(line.stop_downstream, StreamlineStop::kLeftGrid);
  }
}

}  // namespace
}  // namespace panto::render
