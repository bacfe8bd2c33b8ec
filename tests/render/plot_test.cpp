#include "render/plot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace panto::render {
namespace {

bool dark(const cv::Vec3b& p) { return p[0] < 100 && p[1] < 100 && p[2] < 100; }

// Columns of dark pixel runs on one image row, as run centres.
std::vector<double> dark_runs(const cv::Mat& img, int row, int c0, int c1) {
  std::vector<double> centres;
  int start = -1;
  for (int c = c0; c <= c1; ++c) {
    const bool d = c < c1 && dark(img.at<cv::Vec3b>(row, c));
    if (d && start < 0) start = c;
    if (!d && start >= 0) {
      centres.push_back(0.5 * (start + c - 1));
      start = -1;
    }
  }
  return centres;
}

// Ticks of x ∈ [0, 10] and y ∈ [0, 400] are nice and include the range ends; the tick marks
// below / left of the frame land on the pixels the axes mapping gives, to ±1 px.
TEST(Plot, TicksLandAtTheExpectedPixels) {
  LinePlot p;
  p.width_px = 1000;
  p.height_px = 500;
  p.title = "ticks";
  p.x_label = "time (s)";
  p.y_label = "contact force (N)";
  p.x_range = std::make_pair(0.0, 10.0);
  p.y_range = std::make_pair(0.0, 400.0);
  p.series.push_back(make_series("f", {0, 10}, {100, 300}));
  const PlotLayout L = layout_plot(p);
  EXPECT_GE(L.x_ticks.values.size(), 4u);
  EXPECT_LE(L.x_ticks.values.size(), 11u);
  EXPECT_DOUBLE_EQ(L.x_ticks.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(L.x_ticks.values.back(), 10.0);
  const cv::Mat img = render_plot(p);
  const cv::Rect a = L.frame.area_px;
  const auto xs = dark_runs(img, a.y + a.height + 4, a.x - 3, a.x + a.width + 4);
  ASSERT_EQ(xs.size(), L.x_ticks.values.size());
  for (std::size_t k = 0; k < xs.size(); ++k) EXPECT_NEAR(xs[k], L.frame.x_px(L.x_ticks.values[k]), 1.0);
  // y ticks: scan the column just left of the frame, top to bottom.
  std::vector<double> ys;
  int start = -1;
  for (int r = a.y - 3; r <= a.y + a.height + 4; ++r) {
    const bool d = r < a.y + a.height + 4 && dark(img.at<cv::Vec3b>(r, a.x - 4));
    if (d && start < 0) start = r;
    if (!d && start >= 0) ys.push_back(0.5 * (start + r - 1)), start = -1;
  }
  ASSERT_EQ(ys.size(), L.y_ticks.values.size());
  for (std::size_t k = 0; k < ys.size(); ++k)
    EXPECT_NEAR(ys[k], L.frame.y_px(L.y_ticks.values[L.y_ticks.values.size() - 1 - k]), 1.0);
}

// A reference line at 350 N is drawn (dashed, red) on the row the mapping gives.
TEST(Plot, ReferenceLineOnItsRow) {
  LinePlot p;
  p.width_px = 900;
  p.height_px = 450;
  p.series.push_back(make_series("", {0, 1, 2}, {100, 200, 150}));
  p.reference_lines.push_back({350.0, "F_max", cv::Scalar(0, 0, 255)});
  const PlotLayout L = layout_plot(p);
  const cv::Mat img = render_plot(p);
  const int row = int(std::lround(L.frame.y_px(350.0)));
  int red = 0;
  for (int c = L.frame.area_px.x; c < L.frame.area_px.x + L.frame.area_px.width; ++c) {
    const cv::Vec3b px = img.at<cv::Vec3b>(row, c);
    red += px[2] > 200 && px[1] < 120 && px[0] < 120;
  }
  // Dashes 12 px on, 8 off: ~60 % coverage, less the label.
  EXPECT_GT(red, L.frame.area_px.width / 3);
}

TEST(Plot, LogAxisAndErrors) {
  LinePlot p;
  p.log_y = true;
  p.series.push_back(make_series("psd", {1, 2, 3}, {1e-3, 1e2, 1e-1}));
  const PlotLayout L = layout_plot(p);
  EXPECT_DOUBLE_EQ(L.frame.y_lo, 1e-3);
  EXPECT_DOUBLE_EQ(L.frame.y_hi, 1e2);
  EXPECT_NEAR(L.frame.y_px(1.0), L.frame.area_px.y + L.frame.area_px.height * 0.4, 1e-9);
  p.series.push_back(make_series("bad", {1, 2}, {1}));
  EXPECT_THROW(layout_plot(p), InputError);
}

// A logarithmic x axis (a Bode plot) spans whole decades: 0.3–2000 Hz → 0.1–10 000, and the
// decades sit equally spaced, 1/5 of the width apart (5 decades); x <= 0 is left out.
TEST(Plot, LogXAxisSpansWholeDecades) {
  LinePlot p;
  p.log_x = true;
  p.series.push_back(make_series("gain", {0.0, 0.3, 20.0, 2000.0}, {1, 2, 3, 4}));
  const PlotLayout L = layout_plot(p);
  EXPECT_DOUBLE_EQ(L.frame.x_lo, 0.1);
  EXPECT_DOUBLE_EQ(L.frame.x_hi, 1e4);
  ASSERT_EQ(L.x_ticks.values.size(), 6u);
  const cv::Rect& a = L.frame.area_px;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(L.frame.x_px(std::pow(10.0, k - 1)), a.x + a.width * k / 5.0, 1e-9);
  EXPECT_FALSE(render_plot(p).empty());
}

// A series of width 0 with markers is a scatter: its discs are drawn, nothing between them.
TEST(Plot, MarkersOnlySeriesDrawsNoLine) {
  LinePlot p;
  p.width_px = 900;
  p.height_px = 450;
  p.legend = false;
  p.x_range = std::make_pair(0.0, 10.0);
  p.y_range = std::make_pair(0.0, 10.0);
  PlotSeries s = make_series("poles", {1, 9}, {5, 5});
  s.colour_bgr = cv::Scalar(0, 0, 255);
  s.markers = true;
  s.width_px = 0;
  p.series.push_back(s);
  const PlotLayout L = layout_plot(p);
  const cv::Mat img = render_plot(p);
  auto red = [&](double x, double y) {
    const cv::Vec3b px = img.at<cv::Vec3b>(int(std::lround(L.frame.y_px(y))), int(std::lround(L.frame.x_px(x))));
    return px[2] > 200 && px[1] < 100 && px[0] < 100;
  };
  EXPECT_TRUE(red(1, 5));
  EXPECT_TRUE(red(9, 5));
  EXPECT_FALSE(red(5, 5));
}

// An impulsive start (one sample of 100 among 1000 of order 1) is left out of the range.
TEST(Plot, RangeFractionIgnoresAStartUpSpike) {
  LinePlot p;
  std::vector<double> t, y;
  for (int k = 0; k < 1000; ++k) {
    t.push_back(k);
    y.push_back(k == 2 ? 100.0 : 1.0 + 0.001 * k);
  }
  p.series.push_back(make_series("Cd", t, y));
  EXPECT_GE(layout_plot(p).frame.y_hi, 100.0);
  p.y_range_fraction = 0.99;
  EXPECT_LE(layout_plot(p).frame.y_hi, 3.0);
}

TEST(HeatMap, CornersTakeTheColourMapEnds) {
  HeatMap m;
  m.width_px = 800;
  m.height_px = 600;
  m.x = {1, 2, 3, 4};
  m.y = {10, 20, 30};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) m.values.push_back(i + 4 * j);
  m.optimum = PlotMarker{1, 10, "min"};
  m.annotate = false;
  const cv::Mat img = render_heat_map(m);
  ASSERT_EQ(img.size(), cv::Size(800, 600));
  // Scan for the brightest yellow (max value, top-right cell).
  const Colormap viridis;
  const Rgb hi = viridis.at(1.0);
  int found = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      found += std::abs(p[2] - hi.r) < 3 && std::abs(p[1] - hi.g) < 3 && std::abs(p[0] - hi.b) < 3;
    }
  EXPECT_GT(found, 5000);
  m.values.pop_back();
  EXPECT_THROW(render_heat_map(m), InputError);
}

// A contour of a field linear in x at the middle column's centre: its colour appears in a
// vertical band there and nowhere else; a contour of another size is refused.
TEST(HeatMap, ContourIsDrawnWhereItsFieldCrossesTheLevel) {
  HeatMap m;
  m.width_px = 800;
  m.height_px = 600;
  m.x = {0, 1, 2, 3, 4};
  m.y = {0, 1, 2};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) m.values.push_back(j);
  HeatMapContour c;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) c.values.push_back(100.0 * i);
  c.level = 250;  // between x = 2 and x = 3: at x = 2.5
  c.colour_bgr = cv::Scalar(255, 0, 255);
  m.contours.push_back(c);
  m.annotate = false;
  const cv::Mat img = render_heat_map(m);
  int lo = img.cols, hi = -1, count = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int col = 0; col < img.cols; ++col) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, col);
      if (p[0] > 240 && p[1] < 20 && p[2] > 240) {
        lo = std::min(lo, col);
        hi = std::max(hi, col);
        ++count;
      }
    }
  ASSERT_GT(count, 100);
  EXPECT_LT(hi - lo, 12);  // one vertical line, 3 px wide with its anti-aliasing
  m.contours[0].values.pop_back();
  EXPECT_THROW(render_heat_map(m), InputError);
}

}  // namespace
}  // namespace panto::render
