#include "render/plot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "render/text.h"

namespace panto::render {

cv::Scalar palette_bgr(int k) {
  static const cv::Scalar kTab10[10] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                        {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127},
                                        {34, 189, 188},  {207, 190, 23}};
  return kTab10[((k % 10) + 10) % 10];
}

PlotSeries make_series(std::string label, std::vector<double> x, std::vector<double> y) {
  PlotSeries s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

namespace {

void draw_dashed(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& colour, int width,
                 LineDash dash) {
  constexpr int kShift = 3;
  auto fixed = [](const cv::Point2d& p) {
    return cv::Point(int(std::lround(p.x * (1 << kShift))), int(std::lround(p.y * (1 << kShift))));
  };
  if (dash == LineDash::kSolid) {
    std::vector<cv::Point> q;
    q.reserve(pts.size());
    for (const auto& p : pts) {
      const cv::Point f = fixed(p);
      if (q.empty() || f != q.back()) q.push_back(f);
    }
    if (q.size() >= 2) cv::polylines(img, q, false, colour, width, cv::LINE_AA, kShift);
    return;
  }
  const double on = dash == LineDash::kDashed ? 12.0 : 3.0, off = dash == LineDash::kDashed ? 8.0 : 5.0;
  double phase = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const cv::Point2d d = pts[k] - pts[k - 1];
    const double len = std::hypot(d.x, d.y);
    double s = 0.0;
    while (s < len) {
      const double period_pos = std::fmod(phase + s, on + off);
      const bool drawing = period_pos < on;
      const double run = std::min(len - s, drawing ? on - period_pos : on + off - period_pos);
      if (drawing)
        cv::line(img, fixed(pts[k - 1] + d * (s / len)), fixed(pts[k - 1] + d * ((s + run) / len)), colour, width,
                 cv::LINE_AA, kShift);
      s += run;
    }
    phase += len;
  }
}

void finite_range(const std::vector<double>& v, double& lo, double& hi, bool positive_only) {
  for (double x : v)
    if (std::isfinite(x) && (!positive_only || x > 0)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
}

}  // namespace

PlotLayout layout_plot(const LinePlot& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const PlotSeries& s = p.series[k];
    if (s.x.size() != s.y.size())
      throw InputError("plot \"" + p.title + "\" series \"" + s.label + "\" sizes",
                       std::to_string(s.x.size()) + " x, " + std::to_string(s.y.size()) + " y", "equal");
    finite_range(s.x, x_lo, x_hi, p.log_x);
    if (p.y_range_fraction < 1.0) {
      const ValueRange r = auto_range(s.y, false, 0.5 + 0.5 * p.y_range_fraction);
      y_lo = std::min(y_lo, r.lo);
      y_hi = std::max(y_hi, r.hi);
    } else {
      finite_range(s.y, y_lo, y_hi, p.log_y);
    }
  }
  for (const ReferenceLine& r : p.reference_lines) {
    if (r.vertical) {
      if (p.log_x && !(r.value > 0)) continue;
      x_lo = std::min(x_lo, r.value);
      x_hi = std::max(x_hi, r.value);
    } else if (!p.log_y || r.value > 0) {
      y_lo = std::min(y_lo, r.value);
      y_hi = std::max(y_hi, r.value);
    }
  }
  if (!(x_lo <= x_hi)) x_lo = p.log_x ? 1 : 0, x_hi = p.log_x ? 10 : 1;
  if (!(y_lo <= y_hi)) y_lo = p.log_y ? 1 : 0, y_hi = p.log_y ? 10 : 1;
  if (!p.log_y && y_hi > y_lo) {  // headroom so that a limit line never sits on the frame
    const double pad = 0.04 * (y_hi - y_lo);
    y_hi += pad;
    if (y_lo != 0.0) y_lo -= pad;
  }
  const bool markers = std::any_of(p.series.begin(), p.series.end(), [](const PlotSeries& s) { return s.markers; });
  if (markers && x_hi > x_lo && !p.log_x) {  // room for the marker discs at the ends
    const double pad = 0.03 * (x_hi - x_lo);
    x_lo -= pad;
    x_hi += pad;
  }
  if (p.x_range) std::tie(x_lo, x_hi) = *p.x_range;
  if (p.y_range) std::tie(y_lo, y_hi) = *p.y_range;

  PlotLayout L;
  L.font_px = default_font_px(p.width_px, std::max(p.height_px, p.width_px / 2));
  const int fs = L.font_px;
  const int tick_fs = std::max(10, fs * 9 / 10);
  // Time axes fill their data range exactly; other axes round out to whole ticks.
  const int n_x = std::max(3, p.width_px / (7 * fs));
  L.x_ticks = p.log_x ? log_ticks(x_lo, x_hi) : nice_ticks(x_lo, x_hi, n_x, false);
  if (!p.x_range && !p.log_x) {
    // Keep the data range if rounding would add more than 5 % of empty axis.
    const Ticks wide = nice_ticks(x_lo, x_hi, n_x, true);
    if ((wide.hi - wide.lo) <= 1.05 * (x_hi - x_lo)) L.x_ticks = wide;
  }
  const int n_y = std::max(3, p.height_px / (4 * fs));
  if (p.log_y) {
    L.y_ticks = log_ticks(y_lo, y_hi);
  } else {
    L.y_ticks = nice_ticks(y_lo, y_hi, n_y, !p.y_range.has_value());
  }
  int label_w = 0;
  for (double v : L.y_ticks.values) {
    const std::string s = p.log_y ? std::string("1e-10") : format_tick(v, L.y_ticks.step);
    label_w = std::max(label_w, text_size(s, tick_fs).width);
  }
  const int left = 7 + 4 + label_w + 10 + fs + 12;
  const int bottom = 7 + 3 + tick_fs + 6 + fs + 14;
  const int top = p.title.empty() ? fs : 2 * fs + 14;
  const int right = std::max(24, text_size(format_tick(L.x_ticks.hi, L.x_ticks.step), tick_fs).width / 2 + 10);
  L.frame.area_px = cv::Rect(left, top, std::max(10, p.width_px - left - right), std::max(10, p.height_px - top - bottom));
  L.frame.x_lo = L.x_ticks.lo;
  L.frame.x_hi = L.x_ticks.hi;
  L.frame.y_lo = L.y_ticks.lo;
  L.frame.y_hi = L.y_ticks.hi;
  if (L.frame.x_hi <= L.frame.x_lo) L.frame.x_hi = L.frame.x_lo + 1;
  L.frame.log_y = p.log_y;
  L.frame.log_x = p.log_x;
  return L;
}

cv::Mat render_plot(const LinePlot& p) {
  const PlotLayout L = layout_plot(p);
  const AxesFrame& f = L.frame;
  cv::Mat image(p.height_px, p.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  AxesStyle style;
  style.font_px = L.font_px;
  // Grid and axes first so that the data is drawn over the grid lines.
  draw_axes(image, f, L.x_ticks, L.y_ticks, p.x_label, p.y_label, style);
  cv::Mat area = image(f.area_px);
  auto local = [&](double x, double y) {
    return cv::Point2d(f.x_px(x) - f.area_px.x, f.y_px(y) - f.area_px.y);
  };
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const PlotSeries& s = p.series[k];
    const cv::Scalar colour = s.colour_bgr.value_or(palette_bgr(int(k)));
    std::vector<cv::Point2d> run;
    auto flush = [&] {
      if (s.width_px > 0) draw_dashed(area, run, colour, std::max(1, int(std::lround(s.width_px))), s.dash);
      run.clear();
    };
    // Decimate dense series to about two points per pixel column (min/max kept).
    const double px_per_point = s.x.size() > 1 ? f.area_px.width / double(s.x.size()) : 1.0;
    const std::size_t stride = px_per_point < 0.25 ? std::size_t(0.25 / px_per_point) : 1;
    for (std::size_t i = 0; i < s.x.size(); i += stride) {
      double lo_y = s.y[i], hi_y = s.y[i];
      std::size_t ilo = i, ihi = i;
      for (std::size_t m = i; m < std::min(s.x.size(), i + stride); ++m) {
        if (s.y[m] < lo_y) lo_y = s.y[m], ilo = m;
        if (s.y[m] > hi_y) hi_y = s.y[m], ihi = m;
      }
      for (std::size_t m : {std::min(ilo, ihi), std::max(ilo, ihi)}) {
        if (!std::isfinite(s.x[m]) || !std::isfinite(s.y[m]) || (p.log_y && s.y[m] <= 0) || (p.log_x && s.x[m] <= 0)) {
          flush();
          continue;
        }
        run.push_back(local(s.x[m], s.y[m]));
        if (ilo == ihi) break;
      }
    }
    flush();
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && !(p.log_x && s.x[i] <= 0) && !(p.log_y && s.y[i] <= 0))
          cv::circle(area, local(s.x[i], s.y[i]), 5, colour, -1, cv::LINE_AA);
  }
  const int fs = L.font_px;
  const int small = std::max(10, fs * 85 / 100);
  // vertical lines' labels in rows at the top: a label goes to the first row where it does not
  // overlap one drawn before (two marks a few hertz apart stay readable)
  std::vector<std::vector<std::pair<int, int>>> label_rows;
  auto label_row = [&](int x0, int x1) {
    for (std::size_t row = 0;; ++row) {
      if (row == label_rows.size()) label_rows.emplace_back();
      bool free = true;
      for (const auto& [a, b] : label_rows[row]) free = free && (x1 < a || x0 > b);
      if (free) {
        label_rows[row].push_back({x0, x1});
        return int(row);
      }
    }
  };
  for (const ReferenceLine& r : p.reference_lines) {
    if ((r.vertical && p.log_x && !(r.value > 0)) || (!r.vertical && p.log_y && !(r.value > 0))) continue;
    std::vector<cv::Point2d> pts;
    if (r.vertical)
      pts = {local(r.value, f.y_lo), local(r.value, f.y_hi)};
    else
      pts = {local(f.x_lo, r.value), local(f.x_hi, r.value)};
    draw_dashed(area, pts, r.colour_bgr, 2, r.dash);
    if (!r.label.empty()) {
      if (r.vertical) {
        const int x0 = int(pts[0].x) + 8, row = label_row(x0, x0 + text_size(r.label, small).width + 8);
        draw_text_boxed(area, r.label, cv::Point(x0, 8 + row * (small + 10)), small, r.colour_bgr, HAlign::kLeft,
                        VAlign::kTop);
      }
      else
        draw_text_boxed(area, r.label, cv::Point(10, int(pts[0].y) - 5), small, r.colour_bgr, HAlign::kLeft,
                        VAlign::kBottom);
    }
  }
  for (const PlotMarker& m : p.markers) {
    const cv::Point2d c = local(m.x, m.y);
    cv::drawMarker(area, c, m.colour_bgr, cv::MARKER_TRIANGLE_DOWN, 18, 3, cv::LINE_AA);
    if (!m.label.empty())
      draw_text_boxed(area, m.label, cv::Point(int(c.x) + 12, int(c.y) - 8), small, m.colour_bgr, HAlign::kLeft,
                      VAlign::kBottom);
  }
  if (p.legend) {
    std::vector<std::size_t> entries;
    int w = 0;
    for (std::size_t k = 0; k < p.series.size(); ++k)
      if (!p.series[k].label.empty()) {
        entries.push_back(k);
        w = std::max(w, text_size(p.series[k].label, small).width);
      }
    if (!entries.empty()) {
      const int row = small + 8;
      const cv::Rect box(f.area_px.width - w - 60 - 10, 10, w + 60, int(entries.size()) * row + 10);
      cv::Mat roi = area(box & cv::Rect(0, 0, area.cols, area.rows));
      cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
      cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);
      cv::rectangle(area, box, cv::Scalar(160, 160, 160), 1);
      for (std::size_t e = 0; e < entries.size(); ++e) {
        const PlotSeries& s = p.series[entries[e]];
        const int y = box.y + 5 + int(e) * row + row / 2;
        const cv::Scalar colour = s.colour_bgr.value_or(palette_bgr(int(entries[e])));
        if (s.width_px > 0) draw_dashed(area, {cv::Point2d(box.x + 8, y), cv::Point2d(box.x + 44, y)}, colour, 3, s.dash);
        if (s.markers) cv::circle(area, cv::Point(box.x + 26, y), 5, colour, -1, cv::LINE_AA);
        draw_text(area, s.label, {box.x + 52, y}, small, {0, 0, 0}, HAlign::kLeft, VAlign::kMiddle);
      }
    }
  }
  cv::rectangle(image, f.area_px, cv::Scalar(0, 0, 0), style.line_width_px, cv::LINE_8);
  if (!p.title.empty())
    draw_text(image, p.title, {p.width_px / 2, fs / 2 + 2}, fs + 2, {0, 0, 0}, HAlign::kCenter, VAlign::kTop);
  return image;
}

namespace {
// Marching squares over the cells' centres: in each square of four neighbouring centres the
// level crosses the edges whose ends lie on either side; two crossings make a segment (the
// saddle case, four, takes them in edge order). A square with a non-finite corner is skipped.
void draw_heat_map_contour(cv::Mat& image, const AxesFrame& f, const HeatMap& m, const HeatMapContour& c, int font_px) {
  const std::size_t nx = m.x.size(), ny = m.y.size();
  if (c.values.size() != nx * ny) throw InputError("heat map contour \"" + c.label + "\": values", std::to_string(c.values.size()),
                                                   std::to_string(nx * ny) + " (one per cell)");
  std::vector<std::pair<cv::Point2d, cv::Point2d>> segments;
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t corner[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
      double v[4];
      bool finite = true;
      for (int k = 0; k < 4; ++k) {
        v[k] = c.values[corner[k][0] + nx * corner[k][1]] - c.level;
        finite = finite && std::isfinite(v[k]);
      }
      if (!finite) continue;
      std::vector<cv::Point2d> cross;
      for (int k = 0; k < 4; ++k) {
        const int l = (k + 1) % 4;
        if ((v[k] < 0) == (v[l] < 0)) continue;
        const double w = v[k] / (v[k] - v[l]);
        const double x = m.x[corner[k][0]] + w * (m.x[corner[l][0]] - m.x[corner[k][0]]);
        const double y = m.y[corner[k][1]] + w * (m.y[corner[l][1]] - m.y[corner[k][1]]);
        cross.push_back(f.px(x, y));
      }
      for (std::size_t k = 0; k + 1 < cross.size(); k += 2) segments.push_back({cross[k], cross[k + 1]});
    }
  for (const auto& [a, b] : segments) cv::line(image, a, b, cv::Scalar(255, 255, 255), 6, cv::LINE_AA);
  for (const auto& [a, b] : segments) cv::line(image, a, b, c.colour_bgr, 3, cv::LINE_AA);
  if (!segments.empty() && !c.label.empty()) {
    const cv::Point2d at = segments[segments.size() / 2].first;
    draw_text_boxed(image, c.label, cv::Point(int(at.x) + 10, int(at.y) - 10), font_px, c.colour_bgr, HAlign::kLeft,
                    VAlign::kBottom);
  }
}
}  // namespace

cv::Mat render_heat_map(const HeatMap& m) {
  const std::size_t nx = m.x.size(), ny = m.y.size();
  if (nx == 0 || ny == 0 || m.values.size() != nx * ny)
    throw InputError("heat map \"" + m.title + "\" values", std::to_string(m.values.size()),
                     "nx·ny = " + std::to_string(nx) + "·" + std::to_string(ny));
  // Cell edges halfway between centres; outer edges mirror the first and last half-widths.
  auto edges = [](const std::vector<double>& c) {
    std::vector<double> e(c.size() + 1);
    if (c.size() == 1) return std::vector<double>{c[0] - 0.5, c[0] + 0.5};
    for (std::size_t k = 1; k < c.size(); ++k) e[k] = 0.5 * (c[k - 1] + c[k]);
    e.front() = c.front() - (e[1] - c.front());
    e.back() = c.back() + (c.back() - e[c.size() - 1]);
    return e;
  };
  const std::vector<double> ex = edges(m.x), ey = edges(m.y);
  const int fs = default_font_px(m.width_px, m.height_px);
  AxesStyle style;
  style.font_px = fs;
  style.grid_lines = false;
  const int tick_fs = std::max(10, fs * 9 / 10);
  const Ticks xt = nice_ticks(ex.front(), ex.back(), std::max(3, m.width_px / (7 * fs)), false);
  const Ticks yt = nice_ticks(ey.front(), ey.back(), std::max(3, m.height_px / (4 * fs)), false);
  int label_w = 0;
  for (double v : yt.values) label_w = std::max(label_w, text_size(format_tick(v, yt.step), tick_fs).width);
  const int left = 7 + 4 + label_w + 10 + fs + 12;
  const int bottom = 7 + 3 + tick_fs + 6 + fs + 14;
  const int top = m.title.empty() ? fs : 2 * fs + 14;
  const int bar_w = std::max(16, fs);
  const int right = bar_w + 7 * fs + 30;
  AxesFrame f;
  f.area_px = cv::Rect(left, top, m.width_px - left - right, m.height_px - top - bottom);
  f.x_lo = ex.front();
  f.x_hi = ex.back();
  f.y_lo = ey.front();
  f.y_hi = ey.back();
  cv::Mat image(m.height_px, m.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const Colormap cmap(m.colormap);
  const ValueRange range = auto_range(m.values, m.symmetric_range, 1.0);
  const int small = std::max(10, fs * 8 / 10);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = m.values[i + nx * j];
      const cv::Point p0(int(std::lround(f.x_px(ex[i]))), int(std::lround(f.y_px(ey[j + 1]))));
      const cv::Point p1(int(std::lround(f.x_px(ex[i + 1]))), int(std::lround(f.y_px(ey[j]))));
      const cv::Scalar c = std::isfinite(v) ? cmap.bgr(range.normalise(v)) : cv::Scalar(200, 200, 200);
      cv::rectangle(image, p0, p1, c, -1);
      if (m.annotate && std::isfinite(v)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4g", v);
        const cv::Size ts = text_size(buf, small);
        if (ts.width + 6 < p1.x - p0.x && ts.height + 4 < p1.y - p0.y) {
          const double t = range.normalise(v);
          const cv::Scalar ink = (cmap.kind() == ColormapKind::kCoolWarm || t > 0.55) ? cv::Scalar(0, 0, 0)
                                                                                      : cv::Scalar(255, 255, 255);
          draw_text(image, buf, {(p0.x + p1.x) / 2, (p0.y + p1.y) / 2}, small, ink, HAlign::kCenter, VAlign::kMiddle);
        }
      }
    }
  draw_axes(image, f, xt, yt, m.x_label, m.y_label, style);
  for (const HeatMapContour& c : m.contours) draw_heat_map_contour(image, f, m, c, small);
  if (m.optimum) {
    const cv::Point2d c = f.px(m.optimum->x, m.optimum->y);
    cv::drawMarker(image, c, cv::Scalar(255, 255, 255), cv::MARKER_STAR, 34, 6, cv::LINE_AA);
    cv::drawMarker(image, c, m.optimum->colour_bgr, cv::MARKER_STAR, 30, 3, cv::LINE_AA);
    if (!m.optimum->label.empty()) {
      const bool right_half = c.x > f.area_px.x + f.area_px.width / 2;
      draw_text_boxed(image, m.optimum->label, cv::Point(int(c.x) + (right_half ? -22 : 22), int(c.y) - 18), small + 2,
                      {0, 0, 0}, right_half ? HAlign::kRight : HAlign::kLeft, VAlign::kBottom);
    }
  }
  const cv::Rect bar(f.area_px.x + f.area_px.width + fs, f.area_px.y, bar_w, f.area_px.height);
  draw_colour_bar(image, bar, cmap, range, m.colour_label, style);
  if (!m.title.empty())
    draw_text(image, m.title, {m.width_px / 2, fs / 2 + 2}, fs + 2, {0, 0, 0}, HAlign::kCenter, VAlign::kTop);
  return image;
}

}  // namespace panto::render
