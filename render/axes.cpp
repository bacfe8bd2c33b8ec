#include "render/axes.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "render/text.h"

namespace panto::render {

double AxesFrame::x_px(double x) const {
  if (log_x)
    return area_px.x + (std::log10(std::max(x, 1e-300)) - std::log10(x_lo)) / (std::log10(x_hi) - std::log10(x_lo)) *
                           area_px.width;
  return area_px.x + (x - x_lo) / (x_hi - x_lo) * area_px.width;
}

double AxesFrame::y_px(double y) const {
  double t;
  if (log_y)
    t = (std::log10(std::max(y, 1e-300)) - std::log10(y_lo)) / (std::log10(y_hi) - std::log10(y_lo));
  else
    t = (y - y_lo) / (y_hi - y_lo);
  return area_px.y + area_px.height - t * area_px.height;
}

namespace {
std::string log_label(double v) {
  const int e = static_cast<int>(std::lround(std::log10(v)));
  if (e >= -2 && e <= 3) return format_tick(v, v);
  return "1e" + std::to_string(e);
}
}  // namespace

void draw_axes(cv::Mat& image, const AxesFrame& f, const Ticks& x_ticks, const Ticks& y_ticks,
               const std::string& x_label, const std::string& y_label, const AxesStyle& style) {
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  const cv::Rect& a = f.area_px;
  const int fs = style.font_px;
  const int tick_fs = std::max(10, fs * 9 / 10);
  int max_label_w = 0;
  for (double v : x_ticks.values) {
    if (v < std::min(f.x_lo, f.x_hi) - 1e-9 * std::abs(f.x_hi - f.x_lo) ||
        v > std::max(f.x_lo, f.x_hi) + 1e-9 * std::abs(f.x_hi - f.x_lo))
      continue;
    const int x = static_cast<int>(std::lround(f.x_px(v)));
    if (style.grid_lines) cv::line(image, {x, a.y}, {x, a.y + a.height}, grid, 1, cv::LINE_AA);
    cv::line(image, {x, a.y + a.height}, {x, a.y + a.height + style.tick_length_px}, black,
             style.line_width_px, cv::LINE_8);
    draw_text(image, f.log_x ? log_label(v) : format_tick(v, x_ticks.step), {x, a.y + a.height + style.tick_length_px + 3},
              tick_fs, black, HAlign::kCenter, VAlign::kTop);
  }
  for (double v : y_ticks.values) {
    const double lo = std::min(f.y_lo, f.y_hi), hi = std::max(f.y_lo, f.y_hi);
    if (v < lo - 1e-9 * (hi - lo) || v > hi + 1e-9 * (hi - lo)) continue;
    const int y = static_cast<int>(std::lround(f.y_px(v)));
    if (style.grid_lines) cv::line(image, {a.x, y}, {a.x + a.width, y}, grid, 1, cv::LINE_AA);
    cv::line(image, {a.x - style.tick_length_px, y}, {a.x, y}, black, style.line_width_px, cv::LINE_8);
    const std::string label = f.log_y ? log_label(v) : format_tick(v, y_ticks.step);
    max_label_w = std::max(max_label_w, text_size(label, tick_fs).width);
    draw_text(image, label, {a.x - style.tick_length_px - 4, y}, tick_fs, black, HAlign::kRight,
              VAlign::kMiddle);
  }
  cv::rectangle(image, a, black, style.line_width_px, cv::LINE_8);
  if (!x_label.empty())
    draw_text(image, x_label, {a.x + a.width / 2, a.y + a.height + style.tick_length_px + 8 + tick_fs + 4},
              fs, black, HAlign::kCenter, VAlign::kTop);
  if (!y_label.empty())
    draw_text(image, y_label, {a.x - style.tick_length_px - 10 - max_label_w, a.y + a.height / 2}, fs,
              black, HAlign::kCenter, VAlign::kBottom, true);
}

void draw_colour_bar(cv::Mat& image, const cv::Rect& bar, const Colormap& cmap, const ValueRange& range,
                     const std::string& label, const AxesStyle& style) {
  for (int r = 0; r < bar.height; ++r) {
    const double t = 1.0 - (r + 0.5) / bar.height;
    cv::line(image, {bar.x, bar.y + r}, {bar.x + bar.width - 1, bar.y + r}, cmap.bgr(t), 1, cv::LINE_8);
  }
  const cv::Scalar black(0, 0, 0);
  cv::rectangle(image, bar, black, 1, cv::LINE_8);
  const Ticks ticks = nice_ticks(range.lo, range.hi, 6, false);
  const int tick_fs = std::max(10, style.font_px * 9 / 10);
  int max_w = 0;
  for (double v : ticks.values) {
    const int y = static_cast<int>(std::lround(bar.y + bar.height - range.normalise(v) * bar.height));
    cv::line(image, {bar.x + bar.width, y}, {bar.x + bar.width + style.tick_length_px, y}, black,
             style.line_width_px, cv::LINE_8);
    const std::string s = format_tick(v, ticks.step);
    max_w = std::max(max_w, text_size(s, tick_fs).width);
    draw_text(image, s, {bar.x + bar.width + style.tick_length_px + 4, y}, tick_fs, black, HAlign::kLeft,
              VAlign::kMiddle);
  }
  if (!label.empty())
    draw_text(image, label, {bar.x + bar.width + style.tick_length_px + 12 + max_w, bar.y + bar.height / 2},
              style.font_px, black, HAlign::kCenter, VAlign::kTop, true);
}

int default_font_px(int width_px, int height_px) {
  return std::clamp(std::min(width_px / 60, height_px / 34), 14, 40);
}

}  // namespace panto::render
