#include "render/field_figure.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lamb_oseen.h"

namespace panto::render {
namespace {

cv::Vec3b pixel_at(const cv::Mat& img, const AxesFrame& f, double x, double y) {
  return img.at<cv::Vec3b>(int(std::lround(f.y_px(y))), int(std::lround(f.x_px(x))));
}

void expect_colour(const cv::Vec3b& px, const Rgb& rgb, int tol, const char* where) {
  EXPECT_NEAR(px[2], rgb.r, tol) << where;
  EXPECT_NEAR(px[1], rgb.g, tol) << where;
  EXPECT_NEAR(px[0], rgb.b, tol) << where;
}

// An OSMesa render of the field s = x over [0, 1] with range [0, 1] must show the colour map
// at t = x: checked at known points, plus a hole (left white), an overset block on top
// (its own value), and a body polygon (grey).
TEST(FieldFigure, ColoursAppearWhereTheFieldPutsThem) {
  auto ctx = make_gl_context();
  Block2D bg = make_cartesian_block("bg", 0, 1, 0, 0.5, 41, 21);
  Field2D s{"s_1", FieldLocation::kNode, {}};
  for (double x : bg.x_m) s.values.push_back(x);
  bg.fields = {s};
  bg.cell_type.assign(static_cast<std::size_t>(bg.cells()), CellType::kField);
  for (int cj = 0; cj < bg.nj - 1; ++cj)
    for (int ci = 16; ci < 24; ++ci) if (cj < 8) bg.cell_type[bg.cell(ci, cj)] = CellType::kHole;  // x∈[0.4,0.6], y<0.2
  Block2D top = make_cartesian_block("component", 0.7, 0.9, 0.3, 0.45, 5, 5);
  top.fields = {{"s_1", FieldLocation::kCell, std::vector<double>(16, 0.0)}};
  Grid2D g;
  g.blocks = {bg, top};
  FieldFigureOptions o;
  o.width_px = 900;
  o.height_px = 600;
  o.title = "ramp";
  o.field = "s_1";
  o.colour_label = "s (1)";
  o.colormap = ColormapKind::kViridis;
  o.range = ValueRange{0.0, 1.0};
  o.iso_levels = std::vector<double>{};
  o.smooth_cell_fields = false;  // the component block's cells are drawn flat
  Polygon2D body;
  body.points_m = {{0.1, 0.3}, {0.2, 0.3}, {0.2, 0.4}, {0.1, 0.4}};
  o.bodies = {body};
  AxesFrame frame;
  const cv::Mat img = render_field_figure(*ctx, g, o, &frame);
  ASSERT_EQ(img.cols, 900);
  ASSERT_EQ(img.rows, 600);
  const Colormap viridis(ColormapKind::kViridis);
  // Tolerance: 8-bit texture quantisation and linear texel interpolation.
  for (double x : {0.05, 0.3, 0.65, 0.95})
    expect_colour(pixel_at(img, frame, x, 0.25), viridis.at(x), 6, "ramp");
  expect_colour(pixel_at(img, frame, 0.5, 0.1), {255, 255, 255}, 0, "hole");
  expect_colour(pixel_at(img, frame, 0.8, 0.4), viridis.at(0.0), 6, "overset block on top");
  expect_colour(pixel_at(img, frame, 0.15, 0.35), {150, 150, 150}, 2, "body");
  // The plot area keeps aspect ratio 1: 1 m across is twice 0.5 m up.
  EXPECT_NEAR(double(frame.area_px.width) / frame.area_px.height, 2.0, 0.02);
}

// Lamb–Oseen vortex in a uniform stream: the full figure (colour map, Q iso-lines,
// streamlines) renders; iso-lines in black and streamlines in white are both present.
TEST(FieldFigure, VortexFigureHasIsoLinesAndStreamlines) {
  auto ctx = make_gl_context();
  Block2D b = make_cartesian_block("bg", -1, 1, -0.5, 0.5, 161, 81);
  test::LambOseen{1.0, 0.1, 0.0, 0.0}.fill(b);
  for (auto* f : {&b.fields[0]}) for (double& u : f->values) u += 2.0;
  add_derived_fields(b);
  Grid2D g;
  g.blocks = {b};
  FieldFigureOptions o;
  o.width_px = 1000;
  o.height_px = 560;
  o.field = "velocity_magnitude_mps";  // sequential map: streamlines drawn white
  o.streamline_seeds_m = seeds_on_line({-0.98, -0.45}, {-0.98, 0.45}, 12);
  AxesFrame frame;
  const cv::Mat img = render_field_figure(*ctx, g, o, &frame);
  const cv::Mat area = img(frame.area_px);
  int dark = 0, white = 0;
  for (int r = 0; r < area.rows; ++r)
    for (int c = 0; c < area.cols; ++c) {
      const cv::Vec3b p = area.at<cv::Vec3b>(r, c);
      dark += p[0] < 40 && p[1] < 40 && p[2] < 40;
      white += p[0] > 245 && p[1] > 245 && p[2] > 245;
    }
  EXPECT_GT(dark, 200);   // iso-lines around the core
  EXPECT_GT(white, 1000); // 12 streamlines across the plot
}

TEST(FieldFigure, MissingFieldIsNamed) {
  auto ctx = make_gl_context();
  Grid2D g;
  g.blocks = {make_cartesian_block("bg", 0, 1, 0, 1, 3, 3)};
  FieldFigureOptions o;
  try {
    render_field_figure(*ctx, g, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_magnitude_mps"), std::string::npos);
  }
}

}  // namespace
}  // namespace panto::render
