// Report plots drawn with OpenCV (anti-aliased lines, FreeType text): line plots for time
// histories and spectra, with reference lines (EN limits), markers and a legend; heat maps
// for two-parameter sweeps with the optimum marked. Axes have nice ticks (render/ticks.h)
// and labelled units; sizes default to what stays legible at report width (~1000 px).
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/axes.h"
#include "render/colormap.h"

namespace panto::render {

enum class LineDash { kSolid, kDashed, kDotted };

/// Colour k of a ten-colour qualitative palette (matplotlib "tab10"), BGR.
cv::Scalar palette_bgr(int k);

struct PlotSeries {
  std::string label;  ///< legend text; "" → not in the legend
  std::vector<double> x, y;
  std::optional<cv::Scalar> colour_bgr;  ///< unset → palette by series index
  double width_px = 2.0;  ///< <= 0: no line, the markers only (a scatter plot)
  LineDash dash = LineDash::kSolid;
  bool markers = false;  ///< circles at the points (sweeps)
};

/// A solid line in the palette colour.
PlotSeries make_series(std::string label, std::vector<double> x, std::vector<double> y);

struct ReferenceLine {
  double value = 0.0;
  std::string label;
  cv::Scalar colour_bgr{40, 40, 200};
  LineDash dash = LineDash::kDashed;
  bool vertical = false;  ///< x = value instead of y = value
};

struct PlotMarker {
  double x = 0.0, y = 0.0;
  std::string label;
  cv::Scalar colour_bgr{0, 0, 220};
};

struct LinePlot {
  int width_px = 1400;
  int height_px = 560;
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> reference_lines;
  std::vector<PlotMarker> markers;
  bool log_y = false;
  bool log_x = false;  ///< decades along x (a Bode plot); points at x <= 0 are left out
  std::optional<std::pair<double, double>> x_range, y_range;  ///< unset → data (+ nice rounding)
  /// < 1: the automatic y range spans this central fraction of each series' values (e.g.
  /// 0.99), so a start-up transient does not flatten the rest; the transient is clipped.
  double y_range_fraction = 1.0;
  bool legend = true;
};

/// Where the data area and ticks of a plot go; render_plot() draws exactly this.
struct PlotLayout {
  AxesFrame frame;
  Ticks x_ticks, y_ticks;
  int font_px = 20;
};

/// Throws panto::InputError if a series has x and y of different lengths.
PlotLayout layout_plot(const LinePlot& plot);
cv::Mat render_plot(const LinePlot& plot);

/// An iso-line drawn over a heat map: where `values` (on the map's cells, values[i + nx·j])
/// crosses `level`, e.g. a constraint's boundary (F_max = 350 N) from another statistic.
struct HeatMapContour {
  std::vector<double> values;
  double level = 0;
  std::string label;
  cv::Scalar colour_bgr{255, 255, 255};
};

struct HeatMap {
  int width_px = 1200;
  int height_px = 800;
  std::string title, x_label, y_label, colour_label;
  std::vector<double> x, y;    ///< cell centres, ascending; nx and ny values
  std::vector<double> values;  ///< values[i + nx·j]; NaN cells are drawn grey
  ColormapKind colormap = ColormapKind::kViridis;
  std::optional<PlotMarker> optimum;
  std::vector<HeatMapContour> contours;  ///< drawn between the cells' centres (marching squares)
  bool symmetric_range = false;  ///< colour range symmetric about 0 (a diverging map of signed values)
  bool annotate = true;  ///< print the value in each cell when cells are large enough
};

/// Throws panto::InputError for inconsistent sizes.
cv::Mat render_heat_map(const HeatMap& map);

}  // namespace panto::render
