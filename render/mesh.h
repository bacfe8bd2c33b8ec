// Triangle meshes and polylines in 3D as plain data, plus tube geometry for streamlines.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace panto::render {

/// Indexed triangle mesh; per-vertex unit normals and one scalar (for colouring) each.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions_m;
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> scalars;
  std::vector<std::uint32_t> indices;  ///< three per triangle

  std::size_t triangles() const { return indices.size() / 3; }
  /// Σ ½‖(b − a) × (c − a)‖ in double precision.
  double area_m2() const;
  /// Appends another mesh (indices shifted).
  void append(const TriangleMesh& other);
};

struct Polyline3D {
  std::vector<Eigen::Vector3d> points_m;
  std::vector<double> scalars;  ///< per point, or empty
};

/// Tubes of `radius_m` with `sides` facets around each polyline; frames are carried along
/// the line by parallel transport (Bishop frame) so tubes do not twist. Scalars are copied
/// from the polyline (0 if absent).
TriangleMesh make_tubes(const std::vector<Polyline3D>& lines, double radius_m, int sides = 8);

}  // namespace panto::render
