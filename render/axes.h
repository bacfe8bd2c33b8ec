// Cartesian axes on an image: data ↔ pixel mapping, frame, ticks, tick labels, axis labels,
// and a vertical colour bar. Shared by line plots, heat maps and field images so that all
// figures of a report look alike.
#pragma once

#include <opencv2/core.hpp>

#include <string>

#include "render/colormap.h"
#include "render/ticks.h"

namespace panto::render {

/// Pixel rectangle of the data area and the data range it shows. y grows upward in data,
/// downward in pixels. `log_y` (`log_x`) maps log10(y) (log10(x)) linearly.
struct AxesFrame {
  cv::Rect area_px;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_y = false;
  bool log_x = false;

  double x_px(double x) const;
  double y_px(double y) const;
  cv::Point2d px(double x, double y) const { return {x_px(x), y_px(y)}; }
};

struct AxesStyle {
  int font_px = 20;
  int tick_length_px = 7;
  int line_width_px = 2;
  bool grid_lines = true;  ///< light lines at the ticks, inside the area
};

/// Draws frame, ticks at `x_ticks` / `y_ticks` values with labels, and the axis labels
/// (y label rotated). Tick marks point outward, so they never hide data.
void draw_axes(cv::Mat& image, const AxesFrame& frame, const Ticks& x_ticks, const Ticks& y_ticks,
               const std::string& x_label, const std::string& y_label, const AxesStyle& style);

/// Vertical colour bar in `bar_px` (low values at the bottom) with ticks and a rotated label
/// to its right.
void draw_colour_bar(cv::Mat& image, const cv::Rect& bar_px, const Colormap& cmap,
                     const ValueRange& range, const std::string& label, const AxesStyle& style);

/// Font height for a figure of this size, legible when the report scales it to ~1000 px wide.
int default_font_px(int width_px, int height_px);

}  // namespace panto::render
