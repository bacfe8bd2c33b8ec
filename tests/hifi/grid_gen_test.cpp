#include "hifi/grid/grid_gen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double distance_to_outline(const Polygon& p, const Vec& x) { return std::abs(p.signed_distance(x)); }

TEST(StretchedDistribution, GeometricFirstSizeLengthAndRatio) {
  const double L = 1.3, h = 0.01;
  const int n = 20;
  const auto s = stretched_distribution(L, n, h);
  ASSERT_EQ(s.size(), 21u);
  EXPECT_EQ(s[0], 0);
  EXPECT_NEAR(s[1], h, 1e-12);
  EXPECT_NEAR(s[n], L, 1e-12);
  const double r = geometric_growth_ratio(L, n, h);
  EXPECT_NEAR(h * (std::pow(r, n) - 1) / (r - 1), L, 1e-12);  // the defining sum
  for (int k = 1; k < n; ++k) EXPECT_NEAR((s[k + 1] - s[k]) / (s[k] - s[k - 1]), r, 1e-10);
  EXPECT_NEAR(max_growth_ratio(s), r, 1e-10);
  EXPECT_EQ(geometric_growth_ratio(1, 4, 0.25), 1);  // uniform
  EXPECT_LT(geometric_growth_ratio(1, 4, 0.4), 1);   // first cell larger than uniform
}

TEST(StretchedDistribution, CellsForGrowthRatio) {
  // n = ⌈ln(1 + L(r − 1)/h)/ln r⌉ = ⌈ln 21/ln 1.2⌉ = ⌈16.70⌉ = 17.
  EXPECT_EQ(cells_for_growth_ratio(1, 0.01, 1.2), 17);
  EXPECT_LE(geometric_growth_ratio(1, 17, 0.01), 1.2);
  EXPECT_GT(geometric_growth_ratio(1, 16, 0.01), 1.2);
}

TEST(StretchedDistribution, TanhOneAndTwoSided) {
  const double L = 2, h = 1e-3;
  const int n = 30;
  const auto s = stretched_distribution(L, n, h, Stretching::tanh);
  EXPECT_NEAR(s[1], h, 1e-12);
  EXPECT_EQ(s[n], L);
  for (int k = 0; k + 1 < n; ++k) EXPECT_GT(s[k + 2] - s[k + 1], s[k + 1] - s[k]);  // cells grow

  const auto t = stretched_distribution_two_sided(L, n, h, 4e-3);
  EXPECT_NEAR(t[1], h, 1e-12);
  EXPECT_NEAR(t[n] - t[n - 1], 4e-3, 1e-12);
  EXPECT_EQ(t[n], L);
  for (int k = 0; k < n; ++k) EXPECT_GT(t[k + 1], t[k]);
  const auto sym = stretched_distribution_two_sided(L, n, h, h);
  for (int k = 0; k <= n; ++k) EXPECT_NEAR(sym[k] + sym[n - k], L, 1e-12);  // symmetric
}

TEST(StretchedDistribution, ImpossibleInputsNameTheField) {
  EXPECT_NE(error_of([] { stretched_distribution(1, 10, 1); }).find("first_m = 1"), std::string::npos);
  EXPECT_NE(error_of([] { stretched_distribution(1, 1, 0.1); }).find("n = 1"), std::string::npos);
  EXPECT_NE(error_of([] { stretched_distribution(1, 10, 0.2, Stretching::tanh); }).find("length_m/n"),
            std::string::npos);
  EXPECT_THROW(stretched_distribution(1, 10, -0.1), InputError);
  EXPECT_THROW(stretched_distribution_two_sided(1, 10, 0.6, 0.5), InputError);
}

TEST(CartesianBlock, UniformNodesPatchesAndQuality) {
  const auto b = cartesian_block(-1, 3, 0, 1, 8, 4);
  ASSERT_EQ(b.nodes.size(), 9u * 5u);
  EXPECT_EQ(b.node(3, 2), Vec(0.5, 0.5));
  EXPECT_EQ(b.node(8, 4), Vec(3, 1));
  EXPECT_EQ(b.side_patch[0], "inlet");
  EXPECT_EQ(b.side_patch[3], "slip");
  EXPECT_FALSE(b.periodic_i);
  const auto q = quality(b);  // cells 0.5 × 0.25
  EXPECT_NEAR(q.min_area_m2, 0.125, 1e-15);
  EXPECT_NEAR(q.max_aspect_ratio, 2, 1e-14);
  EXPECT_NEAR(q.max_skew_deg, 0, 1e-12);
  EXPECT_NEAR(q.max_growth_ratio, 1, 1e-14);
  EXPECT_EQ(q.inverted_cells, 0);
}

TEST(CartesianBlock, ClusteredTowardABody) {
  const double xc = 0.3, dx = 2e-3;
  const auto b = cartesian_block(0, 1, 0, 1, 40, 10, AxisSpacing::clustered(xc, dx), AxisSpacing::clustered(0, 1e-3));
  int k = -1;
  double dmin = 1;
  for (int i = 0; i <= 40; ++i) {
    if (b.node(i, 0).x() == xc) k = i;
    if (i < 40) dmin = std::min(dmin, b.node(i + 1, 0).x() - b.node(i, 0).x());
  }
  ASSERT_GT(k, 0);  // a node exactly at the clustering coordinate
  EXPECT_NEAR(dmin, dx, 1e-12);
  EXPECT_NEAR(b.node(k, 0).x() - b.node(k - 1, 0).x(), dx, 1e-12);
  EXPECT_NEAR(b.node(k + 1, 0).x() - b.node(k, 0).x(), dx, 1e-12);
  EXPECT_NEAR(b.node(0, 1).y(), 1e-3, 1e-12);  // one-sided from the lower end
  EXPECT_EQ(b.node(40, 10), Vec(1, 1));
  EXPECT_GT(quality(b).min_area_m2, 0);
  EXPECT_THROW(cartesian_block(0, 1, 0, 1, 40, 10, AxisSpacing::clustered(1.5, dx)), InputError);
  EXPECT_THROW(cartesian_block(0, 1, 0, 1, 40, 10, AxisSpacing::clustered(0.5, 0.03)), InputError);
}

TEST(Quality, ShearedAndStretchedBlock) {
  // Parallelogram cells: i-edges (0.1, 0), j-edges (0.05 tan 30°, 0.05); area 0.1 × 0.05, corner
  // angles 60° and 120°. j-spacing doubles once: growth ratio 2.
  StructuredBlock b;
  b.ni = 3;
  b.nj = 2;
  const double y[3] = {0, 0.05, 0.15};
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 3; ++i) b.nodes.emplace_back(0.1 * i + y[j] * std::tan(kPi / 6), y[j]);
  const auto q = quality(b);
  EXPECT_NEAR(q.min_area_m2, 0.005, 1e-15);
  EXPECT_NEAR(q.max_skew_deg, 30, 1e-12);
  EXPECT_NEAR(q.max_growth_ratio, 2, 1e-14);
  // Lower row: i-edges 0.1 over j-edges 0.05/cos 30°, so 2 cos 30° = √3.
  EXPECT_NEAR(q.max_aspect_ratio, std::sqrt(3.0), 1e-14);
  std::swap(b.nodes[0], b.nodes[1]);  // fold the first cell
  EXPECT_GE(quality(b).inverted_cells, 1);
}

void expect_valid_o_grid(const Polygon& body, const OGrid& g, double h, double R) {
  const StructuredBlock& b = g.block;
  EXPECT_TRUE(b.periodic_i);
  EXPECT_EQ(b.side_patch[0], "");
  EXPECT_EQ(b.side_patch[1], "");
  for (int j = 0; j <= b.nj; ++j) EXPECT_EQ(b.node(0, j), b.node(b.ni, j));  // exact seam
  for (double a : cell_areas_m2(b)) ASSERT_GT(a, 0);
  EXPECT_EQ(quality(b).inverted_cells, 0);
  const Vec c = body.centroid();
  for (int i = 0; i < b.ni; ++i) {
    EXPECT_LT(distance_to_outline(body, b.node(i, 0)), 1e-12);
    // 1 %: the first node lies at arclength h along a curved i-line and the layer is then
    // shifted along itself by a weight h/(h + Δ) ≪ 1.
    EXPECT_NEAR((b.node(i, 1) - b.node(i, 0)).norm(), h, 0.01 * h);
    EXPECT_NEAR((b.node(i, b.nj) - c).norm(), R, 1e-12);
  }
}

TEST(OGrid, AroundACircle) {
  const double a = 0.05, h = 1e-4, R = 1;
  const auto body = Polygon::circle(a, {0.2, 1.1}, 64);
  // ⌈ln(1 + 0.95 × 0.2/1e-4)/ln 1.2⌉ = 42 cells keep the ratio ≤ 1.2.
  const auto g = o_grid(body, 64, 42, h, R);
  expect_valid_o_grid(body, g, h, R);
  EXPECT_EQ(g.block.side_patch[2], "wall");
  EXPECT_EQ(g.block.side_patch[3], "farfield");
  // Every line is the radial segment from a vertex, of length R − a: one ratio.
  EXPECT_NEAR(g.growth_ratio_min, geometric_growth_ratio(R - a, 42, h), 1e-9);
  EXPECT_NEAR(g.growth_ratio_max, geometric_growth_ratio(R - a, 42, h), 1e-9);
  EXPECT_TRUE(g.growth_ratio_ok);
  EXPECT_EQ(g.n_radial_for_growth_limit, 42);
  EXPECT_FALSE(o_grid(body, 64, 30, h, R).growth_ratio_ok);
  for (int i = 0; i < 64; ++i) EXPECT_NEAR(distance_to_outline(body, g.block.node(i, 1)), h, 0.01 * h);
}

TEST(OGrid, AroundASquareFansAtTheCorners) {
  const double side = 0.1, h = 1e-4, R = 1.5;
  const auto body = Polygon::square(side, {0, 0.5}, 0.2);
  const auto g = o_grid(body, 80, 50, h, R);
  expect_valid_o_grid(body, g, h, R);
  // The corners are wall nodes.
  for (int c = 0; c < 4; ++c) {
    bool found = false;
    for (int i = 0; i < 80; ++i) found |= g.block.node(i, 0) == body.point(c);
    EXPECT_TRUE(found) << "corner " << c;
  }
  // Mid-edge nodes leave the wall orthogonally: their wall distance is the first cell height.
  for (int i = 10; i < 80; i += 20) EXPECT_NEAR(distance_to_outline(body, g.block.node(i, 1)), h, 0.01 * h);
  const auto q = quality(g.block);
  EXPECT_LT(q.max_growth_ratio, 1.6);  // without fanning the corner cell grows 30× its neighbours
  EXPECT_GT(q.min_area_m2, 0);
  // The line from an edge centre is the radial segment of length R − side/2; none is shorter.
  EXPECT_GE(g.n_radial_for_growth_limit, cells_for_growth_ratio(R - side / 2, h, 1.2));
}

TEST(OGrid, ClusteredRoundedRectangleAndErrors) {
  const auto bar = Polygon::rounded_rectangle(0.3, 0.04, 0.01, {0, 0}, 6);
  OGridOptions opt;
  opt.corner_clustering = 2;
  opt.wall_patch = "collector";
  const auto g = o_grid(bar, 120, 40, 5e-5, 1.5, opt);
  expect_valid_o_grid(bar, g, 5e-5, 1.5);
  EXPECT_EQ(g.block.side_patch[2], "collector");
  EXPECT_THROW(o_grid(bar, 120, 40, 5e-5, 0.1), InputError);   // circle cuts the body
  EXPECT_THROW(o_grid(bar, 120, 40, 0.1, 1.5), InputError);    // 40 × 0.1 m exceeds the lines
}

TEST(FirstCellHeight, FlatPlateEstimate) {
  // U = 10 m/s, L = 0.1 m, ν = 1.5e-5 m²/s: Re = 66 667, Re^(1/7) = 4.8884, C_f = 5.3187e-3,
  // u_τ = 10 √(C_f/2) = 0.51569 m/s, y = ν/u_τ = 2.9087e-5 m for y⁺ = 1.
  EXPECT_NEAR(first_cell_height_for_yplus(1, 10, 0.1, 1.5e-5), 2.9087e-5, 1e-8);
  EXPECT_NEAR(first_cell_height_for_yplus(30, 10, 0.1, 1.5e-5), 30 * first_cell_height_for_yplus(1, 10, 0.1, 1.5e-5),
              1e-15);
  EXPECT_THROW(first_cell_height_for_yplus(1, 0, 0.1, 1.5e-5), InputError);
}

TEST(WriteVts, StructuredGridWithAllPointsAndCells) {
  const auto b = cartesian_block(0, 2, 0, 1, 4, 3);
  const auto path = std::filesystem::temp_directory_path() / "panto_grid_gen_test.vts";
  write_vts(b, path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_NE(s.find("<VTKFile type=\"StructuredGrid\""), std::string::npos);
  EXPECT_NE(s.find("WholeExtent=\"0 4 0 3 0 0\""), std::string::npos);
  // Points: (ni + 1)(nj + 1) = 20 lines of "x y 0" after <Points>; cells: 12 areas of 0.5 × 1/3.
  std::istringstream pts(s.substr(s.find("<Points>")));
  std::string line;
  std::getline(pts, line);
  std::getline(pts, line);
  int count = 0;
  double x, y, z, last_x = 0, last_y = 0;
  while (std::getline(pts, line) && line.find('<') == std::string::npos) {
    std::istringstream(line) >> x >> y >> z;
    last_x = x, last_y = y;
    ++count;
  }
  EXPECT_EQ(count, 20);
  EXPECT_EQ(last_x, 2);
  EXPECT_EQ(last_y, 1);
  std::istringstream cells(s.substr(s.find("Name=\"cell_area_m2\"")));
  std::getline(cells, line);
  double area;
  cells >> area;
  EXPECT_NEAR(area, 0.5 / 3, 1e-15);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace panto::hifi
