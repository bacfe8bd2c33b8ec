#include "hifi/grid/polygon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

std::string data(const std::string& name) { return std::string(PANTO_SOURCE_DIR) + "/tests/hifi/data/" + name; }

std::string input_error_of(const std::string& file) {
  try {
    Polygon::from_csv(data(file));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Polygon, SquareAreaPerimeterCentroid) {
  const auto p = Polygon::square(0.2, {1, -3}, 0.7);
  EXPECT_EQ(p.size(), 4);
  EXPECT_NEAR(p.signed_area(), 0.04, 1e-15);  // s², counter-clockwise
  EXPECT_NEAR(p.perimeter(), 0.8, 1e-15);     // 4 s
  EXPECT_NEAR((p.centroid() - Vec(1, -3)).norm(), 0, 1e-14);
}

TEST(Polygon, CircleIsTheInscribedNGon) {
  const double r = 0.05;
  const int n = 64;
  const auto p = Polygon::circle(r, {0.3, 0.4}, n);
  // Inscribed regular n-gon: n triangles of area ½ r² sin(2π/n), sides 2 r sin(π/n).
  EXPECT_NEAR(p.area(), 0.5 * n * r * r * std::sin(2 * kPi / n), 1e-16);
  EXPECT_NEAR(p.perimeter(), 2 * n * r * std::sin(kPi / n), 1e-15);
  EXPECT_TRUE(p.sharp_corners().empty());  // turns of 5.6° < 20°
}

TEST(Polygon, RoundedRectangleArea) {
  const double w = 0.4, h = 0.1, r = 0.02;
  const int m = 9;
  const auto p = Polygon::rounded_rectangle(w, h, r, {0, 0}, m);
  EXPECT_EQ(p.size(), 4 * m);
  // Each r × r corner square holds a fan of m − 1 triangles ½ r² sin(π/(2(m − 1))).
  const double fan = (m - 1) * 0.5 * r * r * std::sin(kPi / (2 * (m - 1)));
  EXPECT_NEAR(p.area(), w * h - 4 * r * r + 4 * fan, 1e-16);
  EXPECT_GT(p.signed_area(), 0);
  EXPECT_TRUE(p.sharp_corners().empty());  // arc turns of 11.25°
  // A radius of half the height leaves no straight short side and no duplicate points.
  EXPECT_NO_THROW(Polygon::rounded_rectangle(w, h, h / 2, {0, 0}, m).validate("stadium"));
  EXPECT_THROW(Polygon::rounded_rectangle(w, h, 0.06, {0, 0}, m), InputError);
}

TEST(Polygon, ContainsAndSignedDistance) {
  const auto sq = Polygon::square(2, {0, 0});  // [−1, 1]²
  EXPECT_TRUE(sq.contains({0, 0}));
  EXPECT_TRUE(sq.contains({1, 0}));   // on an edge
  EXPECT_TRUE(sq.contains({1, 1}));   // on a vertex
  EXPECT_FALSE(sq.contains({1.0000001, 0}));
  EXPECT_FALSE(sq.contains({0, -3}));
  EXPECT_DOUBLE_EQ(sq.signed_distance({0, 0}), -1);
  EXPECT_DOUBLE_EQ(sq.signed_distance({0.5, 0}), -0.5);
  EXPECT_DOUBLE_EQ(sq.signed_distance({3, 0}), 2);
  EXPECT_DOUBLE_EQ(sq.signed_distance({2, 2}), std::sqrt(2.0));  // nearest point is the corner
  EXPECT_NEAR(sq.signed_distance({1, 0.3}), 0, 1e-16);  // rounding in the projection

  // L-shape: the notch [0, 1] × [0, 1] of [−1, 1]² is outside.
  Polygon L{{{-1, -1}, {1, -1}, {1, 0}, {0, 0}, {0, 1}, {-1, 1}}};
  EXPECT_FALSE(L.contains({0.5, 0.5}));
  EXPECT_TRUE(L.contains({-0.5, 0.5}));
  EXPECT_TRUE(L.contains({0.5, -0.5}));
  EXPECT_DOUBLE_EQ(L.signed_distance({0.5, 0.75}), 0.5);   // to the edge x = 0
  EXPECT_EQ(L.sharp_corners().size(), 6u);                  // five 90° corners and one 270°
}

TEST(Polygon, OutwardNormalAtSquareCornerIsTheDiagonal) {
  const auto sq = Polygon::square(1, {0, 0});
  const Vec n = sq.outward_normal_at(2);  // corner (½, ½)
  EXPECT_NEAR((n - Vec(1, 1) / std::sqrt(2.0)).norm(), 0, 1e-15);
  Polygon folded{{{0, 0}, {1, 0}, {0.5, 0}, {0.5, 1}}};  // (1, 0) → (0.5, 0) doubles back
  EXPECT_THROW(folded.validate("folded"), InputError);
}

TEST(Polygon, ResampleKeepsTheSquareCorners) {
  const auto sq = Polygon::square(1, {0, 0}, 0.3);
  const auto r = sq.resample_by_arclength(40);
  ASSERT_EQ(r.size(), 40);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(r.point(10 * c), sq.point(c));  // exact copies
  for (const Vec& p : r.points) EXPECT_LT(std::abs(sq.signed_distance(p)), 1e-15);
  for (int k = 0; k < 40; ++k) EXPECT_NEAR((r.point(k + 1) - r.point(k)).norm(), 0.1, 1e-14);
  EXPECT_EQ(r.sharp_corners(), (std::vector<int>{0, 10, 20, 30}));
}

TEST(Polygon, ResampleCornerClustering) {
  const auto sq = Polygon::square(1, {0, 0});
  const double c = 3, a = (c - 1) / (c + 1);
  const auto r = sq.resample_by_arclength(40, true, c);
  // Documented map x(t) = t − a sin(2πt)/(2π) with 10 edges per side.
  auto x = [&](double t) { return t - a * std::sin(2 * kPi * t) / (2 * kPi); };
  EXPECT_NEAR((r.point(1) - r.point(0)).norm(), x(0.1), 1e-15);
  EXPECT_NEAR((r.point(5) - r.point(4)).norm(), x(0.5) - x(0.4), 1e-15);
  EXPECT_NEAR((r.point(10) - r.point(9)).norm(), 1 - x(0.9), 1e-15);
  EXPECT_EQ(r.point(10), sq.point(1));
}

TEST(Polygon, ResampleUnevenSidesAndNoCorners) {
  // Rectangle 3 × 1: 16 edges split 6, 2, 6, 2 by length.
  Polygon rect{{{0, 0}, {3, 0}, {3, 1}, {0, 1}}};
  const auto r = rect.resample_by_arclength(16);
  EXPECT_EQ(r.point(6), Vec(3, 0));
  EXPECT_EQ(r.point(8), Vec(3, 1));
  EXPECT_EQ(r.point(14), Vec(0, 1));
  EXPECT_THROW(rect.resample_by_arclength(3), InputError);  // 4 corners need ≥ 4 points

  // A 64-gon resampled to 64 points without corners gives back its vertices.
  const auto circ = Polygon::circle(1, {0, 0}, 64);
  const auto rc = circ.resample_by_arclength(64);
  for (int k = 0; k < 64; ++k) EXPECT_NEAR((rc.point(k) - circ.point(k)).norm(), 0, 1e-14);
}

TEST(Polygon, FromCsvFixesOrientationAndDropsTheClosingPoint) {
  const auto p = Polygon::from_csv(data("polygon_square_clockwise.csv"));
  EXPECT_EQ(p.size(), 4);
  EXPECT_DOUBLE_EQ(p.signed_area(), 1);
  EXPECT_DOUBLE_EQ(p.perimeter(), 4);
}

TEST(Polygon, FromCsvErrorsNameFileLineAndValue) {
  const std::string bad = input_error_of("polygon_bad_value.csv");
  EXPECT_NE(bad.find("polygon_bad_value.csv:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("y_m = \"abc\""), std::string::npos) << bad;
  EXPECT_NE(input_error_of("polygon_bow_tie.csv").find("crosses"), std::string::npos);
  EXPECT_NE(input_error_of("polygon_two_points.csv").find("at least 3"), std::string::npos);
  const std::string header = input_error_of("polygon_bad_header.csv");
  EXPECT_NE(header.find("polygon_bad_header.csv:1"), std::string::npos) << header;
  EXPECT_NE(header.find("x_m,y_m"), std::string::npos) << header;
  EXPECT_THROW(Polygon::from_csv(data("no_such_file.csv")), InputError);  // an input that is not there
}

}  // namespace
}  // namespace panto::hifi
