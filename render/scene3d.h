// 3D scenes: lit triangle meshes (iso-surfaces, streamline tubes) and thin lines, meshes coloured by a scalar
// through a colour map or in one colour, rendered with a perspective camera into a
// multisampled framebuffer. Shading is Blinn–Phong with a head light, two-sided (iso-surface
// orientation is not relied on). A colour bar and a title are added after read-back.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/gl_context.h"
#include "render/mesh.h"

namespace panto::render {

struct Camera {
  Eigen::Vector3d eye_m{3, 2, 4};
  Eigen::Vector3d target_m{0, 0, 0};
  Eigen::Vector3d up{0, 1, 0};  ///< y is vertical (DESIGN.md axes)
  double fov_y_deg = 30.0;
};

/// Camera looking at the centre of the box lo–hi from direction (azimuth about y from +z,
/// elevation above the x–z plane), far enough that the whole box is in view.
Camera fit_camera(const Eigen::Vector3d& lo_m, const Eigen::Vector3d& hi_m, double azimuth_deg = 35.0,
                  double elevation_deg = 25.0, double fov_y_deg = 30.0);

struct SceneMesh {
  const TriangleMesh* mesh = nullptr;
  std::optional<cv::Scalar> colour_bgr;  ///< set → one colour; unset → colour map of the scalars
};

struct Scene3DOptions {
  int width_px = 1600;
  int height_px = 1000;
  int samples = 4;
  Camera camera;
  std::string title;
  ColormapKind colormap = ColormapKind::kViridis;
  std::optional<ValueRange> range;  ///< of the colour-mapped scalars; unset → their min–max
  std::string colour_label;         ///< "" → no colour bar
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> box_m;  ///< outlined domain box
  /// Streamlines drawn as thin (1 px, multisampled) lines; make_tubes() gives lit tubes.
  std::vector<Polyline3D> lines;
  cv::Scalar line_colour_bgr{40, 40, 40};
};

cv::Mat render_scene3d(GlContext& context, const std::vector<SceneMesh>& meshes, const Scene3DOptions& options);

}  // namespace panto::render
