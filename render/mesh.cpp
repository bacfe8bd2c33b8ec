#include "render/mesh.h"

#include <Eigen/Geometry>

#include <cmath>

#include "core/units.h"

namespace panto::render {

double TriangleMesh::area_m2() const {
  double area = 0.0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Eigen::Vector3d a = positions_m[indices[t]].cast<double>();
    const Eigen::Vector3d b = positions_m[indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = positions_m[indices[t + 2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

void TriangleMesh::append(const TriangleMesh& o) {
  const auto base = static_cast<std::uint32_t>(positions_m.size());
  positions_m.insert(positions_m.end(), o.positions_m.begin(), o.positions_m.end());
  normals.insert(normals.end(), o.normals.begin(), o.normals.end());
  scalars.insert(scalars.end(), o.scalars.begin(), o.scalars.end());
  for (std::uint32_t i : o.indices) indices.push_back(base + i);
}

TriangleMesh make_tubes(const std::vector<Polyline3D>& lines, double radius_m, int sides) {
  TriangleMesh mesh;
  sides = std::max(3, sides);
  for (const Polyline3D& line : lines) {
    const auto& p = line.points_m;
    if (p.size() < 2) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions_m.size());
    Eigen::Vector3d tangent = (p[1] - p[0]).normalized();
    Eigen::Vector3d normal = tangent.unitOrthogonal();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Eigen::Vector3d next_t =
          (k + 1 < p.size() ? p[k + 1] - p[k] : p[k] - p[k - 1]).normalized();
      const Eigen::Vector3d t_mid = (k == 0 ? next_t : (tangent + next_t).normalized());
      if (t_mid.allFinite()) {
        // Parallel transport: rotate the normal by the rotation taking the old tangent to the new.
        normal = Eigen::Quaterniond::FromTwoVectors(tangent, t_mid) * normal;
        normal = (normal - normal.dot(t_mid) * t_mid).normalized();
        tangent = t_mid;
      }
      const Eigen::Vector3d binormal = tangent.cross(normal);
      const float s = k < line.scalars.size() ? float(line.scalars[k]) : 0.f;
      for (int j = 0; j < sides; ++j) {
        const double phi = 2.0 * kPi * j / sides;
        const Eigen::Vector3d n = std::cos(phi) * normal + std::sin(phi) * binormal;
        mesh.positions_m.push_back((p[k] + radius_m * n).cast<float>());
        mesh.normals.push_back(n.cast<float>());
        mesh.scalars.push_back(s);
      }
      tangent = next_t.allFinite() ? next_t : tangent;
    }
    for (std::size_t k = 0; k + 1 < p.size(); ++k)
      for (int j = 0; j < sides; ++j) {
        const std::uint32_t a = base + std::uint32_t(k * sides + j);
        const std::uint32_t b = base + std::uint32_t(k * sides + (j + 1) % sides);
        const std::uint32_t c = a + std::uint32_t(sides), d = b + std::uint32_t(sides);
        mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
      }
  }
  return mesh;
}

}  // namespace panto::render
