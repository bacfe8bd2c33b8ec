// Wide anti-aliased lines for core-profile GL: each segment becomes a screen-space quad
// (core profile drops line widths above 1), with a square cap half a width long so that
// consecutive segments of a polyline overlap at the joints instead of leaving notches.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

#include "render/gl_context.h"

namespace panto::render {

struct LineStyle {
  cv::Scalar rgba{0, 0, 0, 255};  ///< 0..255, R G B A order
  double width_px = 1.5;
};

/// Collects segments in pixel coordinates (origin bottom-left, y up) and draws them in one
/// call with alpha blending into the bound framebuffer of size width × height.
class LineBatch {
 public:
  LineBatch(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {}
  void add_segment(const Eigen::Vector2d& a_px, const Eigen::Vector2d& b_px, const LineStyle& style);
  void add_polyline(const std::vector<Eigen::Vector2d>& points_px, const LineStyle& style);
  std::size_t segments() const { return vertices_.size() / (6 * kFloatsPerVertex); }
  void draw(GlContext& context) const;

 private:
  static constexpr int kFloatsPerVertex = 6;  // x, y, r, g, b, a
  int width_px_, height_px_;
  std::vector<float> vertices_;
};

}  // namespace panto::render
