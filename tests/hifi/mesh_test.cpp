#include "hifi/grid/mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_grids.h"

namespace panto::hifi {
namespace {

TEST(Mesh, UniformBlockGeometry) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 2, 0, 1, 4, 2, {"in", "out", "bottom", "top"})});
  EXPECT_EQ(m.n_cells, 8);
  EXPECT_EQ(m.n_faces(), 3 * 2 + 4 * 1);  // (ni−1)·nj + ni·(nj−1)
  EXPECT_NEAR(m.total_volume(), 2.0, 1e-15);
  EXPECT_NEAR(m.C[0].x(), 0.25, 1e-15);
  EXPECT_NEAR(m.C[0].y(), 0.25, 1e-15);
  ASSERT_NE(m.patch("out"), nullptr);
  EXPECT_EQ(m.patch("out")->size(), 2u);
  EXPECT_NEAR(m.patch("out")->Sf[0].x(), 0.5, 1e-15);  // outward +x, length 0.5
  EXPECT_NEAR(m.patch("bottom")->Sf[0].y(), -0.5, 1e-15);
  // Closed cells: Σ S_f over each cell's faces (outward) vanishes.
  std::vector<Eigen::Vector2d> sum(std::size_t(m.n_cells), Eigen::Vector2d::Zero());
  for (int f = 0; f < m.n_faces(); ++f) {
    sum[std::size_t(m.owner[std::size_t(f)])] += m.Sf[std::size_t(f)];
    sum[std::size_t(m.neighbour[std::size_t(f)])] -= m.Sf[std::size_t(f)];
  }
  for (const auto& p : m.patches)
    for (std::size_t k = 0; k < p.size(); ++k) sum[std::size_t(p.cell[k])] += p.Sf[k];
  for (const auto& s : sum) EXPECT_LT(s.norm(), 1e-14);
}

TEST(Mesh, PeriodicSidesAreGlued) {
  const Mesh m = assemble_mesh(
      {testing::uniform_block(0, 1, 0, 1, 4, 4, {"periodic", "periodic", "periodic", "periodic"})});
  EXPECT_TRUE(m.patches.empty());
  EXPECT_EQ(m.n_faces(), 2 * 16);
  // Every centroid-to-centroid vector across a seam is one cell long.
  for (const auto& d : m.d) EXPECT_NEAR(d.norm(), 0.25, 1e-15);
  for (double w : m.w) EXPECT_NEAR(w, 0.5, 1e-15);
}

TEST(Mesh, CoincidentBlockSidesAreConnected) {
  auto a = testing::uniform_block(0, 1, 0, 1, 3, 3, {"in", "", "bottom", "top"}, "a");
  auto b = testing::uniform_block(1, 2, 0, 1, 3, 3, {"", "out", "bottom", "top"}, "b");
  const Mesh m = assemble_mesh({a, b});
  EXPECT_EQ(m.n_cells, 18);
  EXPECT_EQ(m.n_faces(), 2 * (2 * 3 + 3 * 2) + 3);
  EXPECT_EQ(m.patch("bottom")->size(), 6u);
  auto lonely = testing::uniform_block(5, 6, 0, 1, 3, 3, {"", "out", "bottom", "top"}, "lonely");
  EXPECT_THROW(assemble_mesh({a, lonely}), std::invalid_argument);
}

}  // namespace
}  // namespace panto::hifi
