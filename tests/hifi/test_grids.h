// Small grids built inline for the hifi tests (the grid generators have their own tests).
#pragma once

#include "hifi/grid_gen.h"
#include "hifi/mesh.h"
#include "hifi/polygon.h"
#include "hifi/pressure_solver.h"
#include "hifi/structured_block.h"

namespace panto::hifi::testing {

/// Uniform Cartesian block [x0, x1] × [y0, y1] with ni × nj cells; patch names per side.
inline StructuredBlock uniform_block(double x0, double x1, double y0, double y1, int ni, int nj,
                                     std::array<std::string, 4> patches, const std::string& name = "box") {
  StructuredBlock b;
  b.name = name;
  b.ni = ni;
  b.nj = nj;
  b.side_patch = patches;
  b.nodes.resize(std::size_t((ni + 1) * (nj + 1)));
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) b.node(i, j) = {x0 + (x1 - x0) * i / ni, y0 + (y1 - y0) * j / nj};
  return b;
}

/// The background of the overset benchmark (studies/cylinder_re100_overset): 200 × 140 cells
/// over 75 × 50 m, clustered to 0.07 m about x = y = 0 (cell aspect ratios up to ~ 25).
inline StructuredBlock overset_benchmark_background() {
  return cartesian_block(-25, 50, -25, 25, 200, 140, AxisSpacing::clustered(0.0, 0.07),
                         AxisSpacing::clustered(0.0, 0.07));
}

/// The wall of the overset benchmark's cylinder (D = 1 m) as its grid sees it.
inline Polygon overset_benchmark_wall() { return Polygon::circle(0.5, {0, 0}, 256); }

/// The overset benchmark's body grid: an O-grid 128 × 40 about overset_benchmark_wall() to
/// r = 1.5 D (first cell 0.005 m), block "body", its wall patch "body" and its outer side
/// `outer_patch` ("overset": a component grid; "farfield": the grid alone).
inline StructuredBlock overset_benchmark_body(const std::string& outer_patch = "overset") {
  OGridOptions opt;
  opt.name = "body";
  opt.wall_patch = "body";
  opt.farfield_patch = outer_patch;
  return o_grid(overset_benchmark_wall(), 128, 40, 0.005, 1.5, opt).block;
}

/// The two-point Laplacian −∇² of a mesh (per unit area integrated over cells) with φ = 0 on
/// every patch face: an SPD M-matrix.
inline FaceMatrix dirichlet_laplacian(const Mesh& m) {
  FaceMatrix A;
  A.resize(m);
  for (int f = 0; f < m.n_faces(); ++f) {
    const double c = m.Sf[std::size_t(f)].squaredNorm() / m.Sf[std::size_t(f)].dot(m.d[std::size_t(f)]);
    A.diag[std::size_t(m.owner[std::size_t(f)])] += c;
    A.diag[std::size_t(m.neighbour[std::size_t(f)])] += c;
    A.off[std::size_t(f)] = -c;
  }
  for (const auto& p : m.patches)
    for (std::size_t k = 0; k < p.size(); ++k)
      A.diag[std::size_t(p.cell[k])] += p.Sf[k].norm() / (p.Cf[k] - m.C[std::size_t(p.cell[k])]).norm();
  return A;
}

}  // namespace panto::hifi::testing
