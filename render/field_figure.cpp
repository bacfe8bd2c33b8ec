#include "render/field_figure.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "render/axes.h"
#include "render/framebuffer.h"
#include "render/gl_program.h"
#include "render/line_batch.h"
#include "render/marching_squares.h"
#include "render/text.h"

namespace panto::render {

namespace {

const char* kScalarVertex = R"(#version 330 core
in vec2 position;
in float scalar;
uniform vec4 view;   // xmin, ymin, xmax, ymax relative to the origin
out float v_scalar;
void main() {
  vec2 ndc = 2.0 * (position - view.xy) / (view.zw - view.xy) - 1.0;
  gl_Position = vec4(ndc, 0.0, 1.0);
  v_scalar = scalar;
})";

const char* kScalarFragment = R"(#version 330 core
in float v_scalar;
uniform vec2 range;
uniform sampler2D colormap;
out vec4 colour;
void main() {
  float t = clamp((v_scalar - range.x) / (range.y - range.x), 0.0, 1.0);
  colour = vec4(texture(colormap, vec2(0.5 / 256.0 + t * 255.0 / 256.0, 0.5)).rgb, 1.0);
})";

bool is_signed_field(const std::string& name) {
  return name.rfind("vorticity", 0) == 0 || name.rfind("q_criterion", 0) == 0 || name.rfind("p_", 0) == 0 ||
         name.rfind("pressure", 0) == 0 || name.rfind("cp", 0) == 0;
}

}  // namespace

std::string field_label(const std::string& name) {
  if (name == "velocity_magnitude_mps") return "velocity magnitude (m/s)";
  if (name == "vorticity_1ps") return "vorticity ω (1/s)";
  if (name == "q_criterion_1ps2") return "Q (1/s²)";
  if (name == "p_Pa" || name == "pressure_Pa") return "pressure p (Pa)";
  if (name == "p_m2ps2") return "kinematic pressure p/ρ (m²/s²)";
  if (name == "u_mps") return "u (m/s)";
  if (name == "v_mps") return "v (m/s)";
  // Fallback: "foo_bar_unit" → "foo bar (unit)"
  const auto cut = name.rfind('_');
  if (cut == std::string::npos) return name;
  std::string base = name.substr(0, cut);
  std::replace(base.begin(), base.end(), '_', ' ');
  std::string unit = name.substr(cut + 1);
  if (unit == "mps") unit = "m/s";
  if (unit == "1ps") unit = "1/s";
  if (unit == "1ps2") unit = "1/s²";
  if (unit == "m2ps2") unit = "m²/s²";
  if (unit == "m2ps") unit = "m²/s";
  return base + " (" + unit + ")";
}

namespace {

// Where the figure's parts go: title on top, axes left and bottom, colour bar right; the data
// area keeps aspect 1.
struct FigureLayout {
  int fs = 0;  ///< font size, px
  int top = 0, bottom = 0, bar_w = 0;
  int height_px = 0;      ///< the image's (o.fit_height shrinks it to the data)
  Eigen::Vector4d view;   ///< xmin, ymin, xmax, ymax, m
  double scale = 0;       ///< pixels per metre
  int pw = 0, ph = 0;     ///< the data area's size, px
  cv::Rect area;          ///< the data area in the image
};

FigureLayout figure_layout(const Grid2D& grid, const FieldFigureOptions& o) {
  FigureLayout l;
  const int fs = default_font_px(o.width_px, o.height_px);
  l.fs = fs;
  l.top = o.title.empty() ? fs : 2 * fs + 12;
  l.bottom = 3 * fs + 20;
  const int left = 5 * fs + 20;
  l.bar_w = std::max(16, fs);
  const int right = l.bar_w + 6 * fs + 30;
  l.view = o.view_m.value_or(grid.bounds_m());
  const Eigen::Vector4d& view = l.view;
  const double vw = view[2] - view[0], vh = view[3] - view[1];
  if (!(vw > 0) || !(vh > 0))
    throw InputError("field figure view", "empty", "xmax > xmin and ymax > ymin");
  const int avail_w = o.width_px - left - right;
  l.height_px = o.height_px;
  if (o.fit_height)
    l.height_px = std::min(o.height_px, l.top + l.bottom + static_cast<int>(std::ceil(avail_w * vh / vw)) + 2);
  const int avail_h = l.height_px - l.top - l.bottom;
  if (avail_w < 16 || avail_h < 16)
    throw InputError("field figure size", std::to_string(o.width_px) + "x" + std::to_string(o.height_px),
                     "large enough for axes and colour bar (at least 400x300)");
  l.scale = std::min(avail_w / vw, avail_h / vh);
  l.pw = std::max(1, static_cast<int>(std::floor(vw * l.scale)));
  l.ph = std::max(1, static_cast<int>(std::floor(vh * l.scale)));
  l.area = cv::Rect(left + (avail_w - l.pw) / 2, l.top + (avail_h - l.ph) / 2, l.pw, l.ph);
  return l;
}

// From metres to the data area's pixels (GL: y up).
struct ToPixels {
  double x0, y0, scale;
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return Eigen::Vector2d((p.x() - x0) * scale, (p.y() - y0) * scale);
  }
};

// One block's triangles of field `f`, positions relative to (cx, cy): node values shaded
// between nodes, cell values flat per cell; holes and non-finite values left out.
void field_triangles(const Block2D& b, const Field2D& f, double cx, double cy, std::vector<float>& vertices,
                     std::vector<unsigned>& indices) {
  if (f.location == FieldLocation::kNode) {
    vertices.reserve(3 * b.x_m.size());
    for (std::size_t n = 0; n < b.x_m.size(); ++n) {
      vertices.push_back(float(b.x_m[n] - cx));
      vertices.push_back(float(b.y_m[n] - cy));
      vertices.push_back(float(f.values[n]));
    }
    for (int cj = 0; cj < b.nj - 1; ++cj)
      for (int ci = 0; ci < b.ni - 1; ++ci) {
        if (b.type(ci, cj) == CellType::kHole) continue;
        const unsigned n0 = unsigned(b.node(ci, cj)), n1 = unsigned(b.node(ci + 1, cj)),
                       n2 = unsigned(b.node(ci + 1, cj + 1)), n3 = unsigned(b.node(ci, cj + 1));
        if (!std::isfinite(f.values[n0] + f.values[n1] + f.values[n2] + f.values[n3])) continue;
        indices.insert(indices.end(), {n0, n1, n2, n0, n2, n3});
      }
  } else {
    for (int cj = 0; cj < b.nj - 1; ++cj)
      for (int ci = 0; ci < b.ni - 1; ++ci) {
        if (b.type(ci, cj) == CellType::kHole) continue;
        const double s = f.values[b.cell(ci, cj)];
        if (!std::isfinite(s)) continue;
        const unsigned base = unsigned(vertices.size() / 3);
        for (int k : {b.node(ci, cj), b.node(ci + 1, cj), b.node(ci + 1, cj + 1), b.node(ci, cj + 1)}) {
          vertices.push_back(float(b.x_m[k] - cx));
          vertices.push_back(float(b.y_m[k] - cy));
          vertices.push_back(float(s));
        }
        indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      }
  }
}

// The colour-mapped field of every block into the bound target. GL coordinates relative to
// the view centre keep float precision on large domains.
void draw_field_fill(GlContext& context, const Grid2D& grid, const FieldFigureOptions& o, const Colormap& cmap,
                     const ValueRange& range, const Eigen::Vector4d& view) {
  const double cx = 0.5 * (view[0] + view[2]), cy = 0.5 * (view[1] + view[3]);
  const GlFunctions& gl = context.gl();
  GlProgram program(context, kScalarVertex, kScalarFragment, {"position", "scalar"});
  GlColormapTexture texture(context, cmap.table256());
  program.use();
  texture.bind(0);
  gl.Uniform1i(program.uniform("colormap"), 0);
  gl.Uniform4f(program.uniform("view"), float(view[0] - cx), float(view[1] - cy), float(view[2] - cx),
               float(view[3] - cy));
  gl.Uniform2f(program.uniform("range"), float(range.lo), float(range.hi));
  for (const Block2D& b : grid.blocks) {
    const Field2D& given = b.field(o.field);
    const bool to_nodes = given.location == FieldLocation::kCell && o.smooth_cell_fields;
    const Field2D smoothed = to_nodes ? Field2D{given.name, FieldLocation::kNode, node_values(b, given)} : Field2D{};
    const Field2D& f = to_nodes ? smoothed : given;
    std::vector<float> vertices;
    std::vector<unsigned> indices;
    field_triangles(b, f, cx, cy, vertices, indices);
    if (indices.empty()) continue;
    GlMesh mesh(context, vertices, {2, 1}, indices);
    mesh.draw(GL_TRIANGLES);
  }
}

// Grid lines (every o.grid_stride-th), the fringe cells' outlines and the blocks' outlines.
void add_grid_lines(LineBatch& lines, const Grid2D& grid, const FieldFigureOptions& o, const ToPixels& to_px) {
  if (!(o.draw_grid || o.draw_fringe || o.draw_block_outlines)) return;
  for (const Block2D& b : grid.blocks) {
    auto node_px = [&](int i, int j) { return to_px({b.x_m[b.node(i, j)], b.y_m[b.node(i, j)]}); };
    const int stride = std::max(1, o.grid_stride);
    const LineStyle grid_line{{80, 80, 80, 110}, 1.0};
    if (o.draw_grid) {
      for (int j = 0; j < b.nj; j += stride)
        for (int i = 0; i + 1 < b.ni; ++i) lines.add_segment(node_px(i, j), node_px(i + 1, j), grid_line);
      for (int i = 0; i < b.ni; i += stride)
        for (int j = 0; j + 1 < b.nj; ++j) lines.add_segment(node_px(i, j), node_px(i, j + 1), grid_line);
    }
    if (o.draw_fringe && !b.cell_type.empty()) {
      const LineStyle fringe{{230, 0, 200, 255}, 1.2};
      for (int cj = 0; cj < b.nj - 1; ++cj)
        for (int ci = 0; ci < b.ni - 1; ++ci)
          if (b.type(ci, cj) == CellType::kFringe) {
            lines.add_segment(node_px(ci, cj), node_px(ci + 1, cj), fringe);
            lines.add_segment(node_px(ci + 1, cj), node_px(ci + 1, cj + 1), fringe);
            lines.add_segment(node_px(ci + 1, cj + 1), node_px(ci, cj + 1), fringe);
            lines.add_segment(node_px(ci, cj + 1), node_px(ci, cj), fringe);
          }
    }
    if (o.draw_block_outlines) {
      const LineStyle edge{{40, 40, 40, 255}, 1.5};
      for (int i = 0; i + 1 < b.ni; ++i) {
        lines.add_segment(node_px(i, 0), node_px(i + 1, 0), edge);
        lines.add_segment(node_px(i, b.nj - 1), node_px(i + 1, b.nj - 1), edge);
      }
      for (int j = 0; j + 1 < b.nj; ++j) {
        lines.add_segment(node_px(0, j), node_px(0, j + 1), edge);
        lines.add_segment(node_px(b.ni - 1, j), node_px(b.ni - 1, j + 1), edge);
      }
    }
  }
}

// The given streamlines and those traced from o.streamline_seeds_m.
void add_streamlines(LineBatch& lines, const Grid2D& grid, const FieldFigureOptions& o, const Colormap& cmap,
                     const ToPixels& to_px) {
  std::vector<Streamline2D> traced_lines;
  if (!o.streamline_seeds_m.empty())
    traced_lines = trace_streamlines(grid, o.streamline_seeds_m, o.streamline_options, o.u_field, o.v_field);
  const cv::Scalar sl_bgr =
      o.streamline_colour_bgr.value_or(cmap.diverging() ? cv::Scalar(70, 70, 70) : cv::Scalar(255, 255, 255));
  const LineStyle sl{{sl_bgr[2], sl_bgr[1], sl_bgr[0], cmap.diverging() ? 140.0 : 235.0}, o.streamline_width_px};
  const std::vector<Streamline2D>& traced = traced_lines;
  for (const std::vector<Streamline2D>* set : {&o.streamlines, &traced})
    for (const Streamline2D& line : *set) {
      std::vector<Eigen::Vector2d> px;
      px.reserve(line.points_m.size());
      for (const auto& p : line.points_m) px.push_back(to_px(p));
      lines.add_polyline(px, sl);
    }
}

// Iso-lines of o.iso_field (Q) at o.iso_levels, or by default at 2 %, 10 % and 30 % of its
// 99.5th percentile of positive values.
void add_iso_lines(LineBatch& lines, const Grid2D& grid, const FieldFigureOptions& o, const ToPixels& to_px) {
  bool have_iso = false;
  for (const Block2D& b : grid.blocks) have_iso = have_iso || b.has(o.iso_field);
  std::vector<double> levels;
  if (o.iso_levels) {
    levels = *o.iso_levels;
  } else if (have_iso) {
    std::vector<double> positive;
    for (const Block2D& b : grid.blocks)
      if (b.has(o.iso_field))
        for (double v : b.field(o.iso_field).values)
          if (v > 0 && std::isfinite(v)) positive.push_back(v);
    if (!positive.empty()) {
      const double q_ref = auto_range(positive, false, 0.995).hi;
      levels = {0.02 * q_ref, 0.1 * q_ref, 0.3 * q_ref};
    }
  }
  const auto iso_rgba = [&] {
    return cv::Scalar(o.iso_colour_bgr[2], o.iso_colour_bgr[1], o.iso_colour_bgr[0], 255);
  }();
  if (!levels.empty()) {
    if (!have_iso) for (const Block2D& b : grid.blocks) b.field(o.iso_field);  // throws, naming it
    for (double level : levels)
      for (const Segment2D& s : iso_lines(grid, o.iso_field, level))
        lines.add_segment(to_px(s.a_m), to_px(s.b_m), {iso_rgba, o.iso_width_px});
  }
}

// The bodies, filled grey and outlined: OpenCV fills concave polygons directly.
void fill_bodies(cv::Mat& plot, const std::vector<Polygon2D>& bodies, const ToPixels& to_px, int ph) {
  for (const Polygon2D& body : bodies) {
    std::vector<cv::Point> pts;
    constexpr int kShift = 4;  // sub-pixel vertices
    for (const auto& p : body.points_m) {
      const Eigen::Vector2d q = to_px(p);
      pts.emplace_back(int(std::lround(q.x() * (1 << kShift))), int(std::lround((ph - q.y()) * (1 << kShift))));
    }
    if (pts.size() < 3) continue;
    cv::fillPoly(plot, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(150, 150, 150), cv::LINE_AA, kShift);
    cv::polylines(plot, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, kShift);
  }
}

}  // namespace

cv::Mat render_field_figure(GlContext& context, const Grid2D& grid, const FieldFigureOptions& o,
                            AxesFrame* frame_out) {
  if (grid.blocks.empty()) throw InputError("field figure grid.blocks", "0 blocks", "at least one block");
  std::vector<double> all_values;
  for (const Block2D& b : grid.blocks) {
    b.validate();
    const Field2D& f = b.field(o.field);
    all_values.insert(all_values.end(), f.values.begin(), f.values.end());
  }
  const bool signed_field = is_signed_field(o.field);
  const Colormap cmap(o.colormap.value_or(signed_field ? ColormapKind::kCoolWarm : ColormapKind::kViridis));
  const ValueRange range = o.range.value_or(auto_range(all_values, cmap.diverging(), o.range_percentile));

  const FigureLayout l = figure_layout(grid, o);
  const int fs = l.fs, pw = l.pw, ph = l.ph;
  const Eigen::Vector4d& view = l.view;
  AxesStyle style;
  style.font_px = fs;
  style.grid_lines = false;
  AxesFrame frame{l.area, view[0], view[2], view[1], view[3], false};
  if (frame_out) *frame_out = frame;

  // the field into a texture, which the multisampled frame buffer takes with the lines over it
  Framebuffer fb(context, pw, ph, o.samples);
  TextureTarget fill(context, pw, ph);
  fill.begin(1.f, 1.f, 1.f);
  context.gl().Disable(GL_DEPTH_TEST);
  draw_field_fill(context, grid, o, cmap, range, view);
  fb.begin(1.f, 1.f, 1.f);
  fill.draw_as_quad();

  LineBatch lines(pw, ph);
  const ToPixels to_px{view[0], view[1], l.scale};
  add_grid_lines(lines, grid, o, to_px);
  add_streamlines(lines, grid, o, cmap, to_px);
  add_iso_lines(lines, grid, o, to_px);  // over the streamlines
  lines.draw(context);
  cv::Mat plot = fb.read_bgr();
  fill_bodies(plot, o.bodies, to_px, ph);

  cv::Mat image(l.height_px, o.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  plot.copyTo(image(l.area));
  const Ticks xt = nice_ticks(view[0], view[2], std::max(3, pw / (6 * fs)), false);
  const Ticks yt = nice_ticks(view[1], view[3], std::max(3, ph / (4 * fs)), false);
  draw_axes(image, frame, xt, yt, "x (m)", "y (m)", style);
  const int bar_h = std::min(ph, l.height_px - l.top - l.bottom);
  const cv::Rect bar(l.area.x + l.area.width + fs, l.area.y + (ph - bar_h) / 2, l.bar_w, bar_h);
  draw_colour_bar(image, bar, cmap, range, o.colour_label.empty() ? field_label(o.field) : o.colour_label, style);
  if (!o.title.empty())
    draw_text(image, o.title, {o.width_px / 2, fs / 2 + 4}, fs + 4, {0, 0, 0}, HAlign::kCenter, VAlign::kTop);
  return image;
}

}  // namespace panto::render
