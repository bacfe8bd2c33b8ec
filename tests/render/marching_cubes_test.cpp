#include "render/marching_cubes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace panto::render {
namespace {

// Velocity u = a r² x + ω ẑ × x: the gradient is the Hessian of φ = a r⁴/4 (symmetric,
// ‖H‖² = f''² + 2 (f'/r)² = 11 a² r⁴) plus a constant rotation W (tr W² = −2ω²), and
// tr(HW) = 0, so Q = −½ tr(∇u ∇u) = ω² − 5.5 a² r⁴: spherical, Q = 0 at r0 = (ω²/5.5a²)^¼.
UniformGrid3D spherical_q_field(int n, double& r0_m) {
  constexpr double kA = 1.0, kOmega = 1.0;
  r0_m = std::pow(kOmega * kOmega / (5.5 * kA * kA), 0.25);
  const double half = 1.5 * r0_m;
  // Off-centre box so the sphere does not share the grid's symmetry planes.
  UniformGrid3D g = make_uniform_grid({-half + 0.013, -half - 0.007, -half + 0.004},
                                      {half + 0.013, half - 0.007, half + 0.004}, n, n, n);
  Field3D u{"u_mps", {}}, v{"v_mps", {}}, w{"w_mps", {}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = g.position_m(i, j, k);
        const double r2 = p.squaredNorm();
        u.values.push_back(float(kA * r2 * p.x() - kOmega * p.y()));
        v.values.push_back(float(kA * r2 * p.y() + kOmega * p.x()));
        w.values.push_back(float(kA * r2 * p.z()));
      }
  g.set_field(u);
  g.set_field(v);
  g.set_field(w);
  add_derived_fields(g);
  return g;
}

// Marching cubes on Q from central differences: the area converges to 4π r0² (the chord
// error of linear interpolation is second order in h); 2 % is the stated acceptance.
TEST(MarchingCubes, SphericalQIsoSurfaceAreaWithinTwoPercent) {
  double r0 = 0;
  const UniformGrid3D g = spherical_q_field(48, r0);
  const TriangleMesh mesh = marching_cubes(g, "q_criterion_1ps2", 0.0, "velocity_magnitude_mps");
  ASSERT_GT(mesh.triangles(), 1000u);
  const double expected = 4 * M_PI * r0 * r0;
  EXPECT_NEAR(mesh.area_m2() / expected, 1.0, 0.02);
  const double h = g.spacing_m.x();
  for (const auto& p : mesh.positions_m) EXPECT_NEAR(p.cast<double>().norm(), r0, h);
  // The colour scalar is |u|: |u|² = a² r⁶ + ω²(x² + y²) ≤ r0²(a² r0⁴ + ω²) on the sphere
  // (2 % for vertices a fraction of a cell off it).
  for (float s : mesh.scalars) EXPECT_LE(s, r0 * std::sqrt(r0 * r0 * r0 * r0 + 1.0) * 1.02);
}

// Watertight and consistently oriented: every edge is shared by exactly two triangles,
// traversed once in each direction; normals and windings point out of {f > level}.
TEST(MarchingCubes, GeneratedTableGivesClosedOrientedSurface) {
  UniformGrid3D g = make_uniform_grid({-1, -1, -1}, {1, 1, 1}, 25, 25, 25);
  Field3D f{"f", {}};
  for (int k = 0; k < 25; ++k)
    for (int j = 0; j < 25; ++j)
      for (int i = 0; i < 25; ++i) {
        const Eigen::Vector3d p = g.position_m(i, j, k);
        // Two blobs joined by a thin neck exercise many of the 256 cases.
        f.values.push_back(float(std::exp(-8 * (p - Eigen::Vector3d(0.35, 0, 0)).squaredNorm()) +
                                 std::exp(-8 * (p + Eigen::Vector3d(0.35, 0.1, 0)).squaredNorm()) +
                                 0.05 * std::sin(9 * p.x()) * std::sin(7 * p.y()) * std::sin(8 * p.z())));
      }
  g.set_field(f);
  const TriangleMesh mesh = marching_cubes(g, "f", 0.5);
  ASSERT_GT(mesh.triangles(), 500u);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) ++directed[{mesh.indices[t + e], mesh.indices[t + (e + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
  }
  int agree = 0;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions_m[mesh.indices[t]], b = mesh.positions_m[mesh.indices[t + 1]],
                          c = mesh.positions_m[mesh.indices[t + 2]];
    const Eigen::Vector3f n = mesh.normals[mesh.indices[t]] + mesh.normals[mesh.indices[t + 1]] +
                              mesh.normals[mesh.indices[t + 2]];
    agree += (b - a).cross(c - a).dot(n) > 0;
  }
  EXPECT_GT(agree, int(0.99 * mesh.triangles()));
}

TEST(MarchingCubes, MissingFieldIsNamed) {
  const UniformGrid3D g = make_uniform_grid({0, 0, 0}, {1, 1, 1}, 3, 3, 3);
  try {
    marching_cubes(g, "q_criterion_1ps2", 0.0);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("q_criterion_1ps2"), std::string::npos);
  }
}

}  // namespace
}  // namespace panto::render
