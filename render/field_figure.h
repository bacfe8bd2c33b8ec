// A 2D flow-field figure: filled colour map of one field over an overset Grid2D (GL,
// per-vertex scalar looked up in a colour-map texture, so colours interpolate in value,
// not in RGB), Q-criterion iso-lines (marching squares), streamlines, body outlines,
// optional grid and fringe outlines; axes in metres with equal aspect, a colour bar with
// units, and a title. The colour map is drawn single-sampled (its interior needs no
// smoothing) and pasted into a multisampled target; lines are drawn there as screen-space
// quads (core-profile GL has no wide lines) and anti-aliased by multisampling.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "render/axes.h"
#include "render/colormap.h"
#include "render/field2d.h"
#include "render/gl_context.h"
#include "render/streamlines.h"

namespace panto::render {

struct Polygon2D {
  std::vector<Eigen::Vector2d> points_m;  ///< closed implicitly
};

struct FieldFigureOptions {
  int width_px = 1600;
  int height_px = 900;
  /// Shrink the height to the data's aspect ratio (no empty bands above and below).
  bool fit_height = false;
  std::string title;
  std::string field = "velocity_magnitude_mps";  ///< filled field (node or cell)
  std::string colour_label;                      ///< "" → derived from the field name
  std::optional<ColormapKind> colormap;          ///< unset → diverging for signed fields
  std::optional<ValueRange> range;               ///< unset → auto_range()
  double range_percentile = 0.995;
  /// Cell fields are averaged to the nodes and shaded smoothly; false draws each cell flat.
  bool smooth_cell_fields = true;

  std::string iso_field = "q_criterion_1ps2";
  /// Iso-line levels of iso_field; unset → 2 %, 10 % and 30 % of the 99.5th-percentile
  /// positive value (vortex cores); empty → no iso-lines.
  std::optional<std::vector<double>> iso_levels;
  cv::Scalar iso_colour_bgr{0, 0, 0};
  double iso_width_px = 1.5;

  std::vector<Streamline2D> streamlines;         ///< traced by the caller, or:
  std::vector<Eigen::Vector2d> streamline_seeds_m;  ///< traced here with streamline_options
  StreamlineOptions streamline_options;
  std::string u_field = "u_mps", v_field = "v_mps";
  /// unset → white over sequential maps, dark grey over diverging ones (light centre)
  std::optional<cv::Scalar> streamline_colour_bgr;
  double streamline_width_px = 1.3;

  std::vector<Polygon2D> bodies;  ///< filled grey, outlined black
  bool draw_grid = false;
  int grid_stride = 1;            ///< every n-th grid line
  bool draw_fringe = false;       ///< outline fringe cells
  bool draw_block_outlines = false;

  std::optional<Eigen::Vector4d> view_m;  ///< (xmin, ymin, xmax, ymax); unset → grid bounds
  int samples = 4;                        ///< multisampling
};

/// Renders the figure; throws panto::InputError if a requested field is missing.
/// `frame_out` (optional) receives the data area and its world range.
cv::Mat render_field_figure(GlContext& context, const Grid2D& grid, const FieldFigureOptions& options,
                            AxesFrame* frame_out = nullptr);

/// "velocity_magnitude_mps" → "velocity magnitude (m/s)", "q_criterion_1ps2" → "Q (1/s²)".
std::string field_label(const std::string& field_name);

}  // namespace panto::render
