// Small grids built inline for the hifi tests (the grid generators have their own tests).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>

#include "core/config.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/run/hifi_case.h"
#include "hifi/grid/mesh.h"
#include "hifi/overset/overset.h"
#include "hifi/grid/polygon.h"
#include "hifi/linalg/pressure_solver.h"
#include "hifi/grid/structured_block.h"

namespace panto::hifi::testing {

/// The rigid pose X_WG: a translation by (x, y) after a rotation by `angle_rad`.
inline Eigen::Isometry2d pose(double x_m, double y_m, double angle_rad) {
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
  X.translate(Eigen::Vector2d(x_m, y_m));
  X.rotate(angle_rad);
  return X;
}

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

/// Polar O-grid between radii r0 (wall, j = 0) and r1 (side `outer_patch`, j = n_radial) about
/// centre_m; i runs clockwise so that the cells are counter-clockwise.
inline StructuredBlock polar_block(const Eigen::Vector2d& centre_m, double r0_m, double r1_m, int n_around,
                                   int n_radial, const std::string& outer_patch = "overset") {
  StructuredBlock b;
  b.name = "body";
  b.ni = n_around;
  b.nj = n_radial;
  b.periodic_i = true;
  b.side_patch = {"", "", "wall", outer_patch};
  b.nodes.resize(std::size_t((n_around + 1) * (n_radial + 1)));
  for (int j = 0; j <= n_radial; ++j)
    for (int i = 0; i <= n_around; ++i) {
      const double theta = -2 * M_PI * (i % n_around) / n_around;
      const double r = r0_m + (r1_m - r0_m) * j / n_radial;
      b.node(i, j) = centre_m + r * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    }
  return b;
}

/// The ring j of a polar block as a counter-clockwise polygon; j = 0 is the wall, the body's
/// outline as the grid sees it, j = nj its outer boundary.
inline Polygon wall_polygon(const StructuredBlock& b, int j = 0) {
  Polygon p;
  for (int i = b.ni; i > 0; --i) p.points.push_back(b.node(i % b.ni, j));
  return p;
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

/// The composite of an overset hifi case, built as app/run_hifi.cpp builds it: the case's
/// Cartesian blocks are component 0, body grid k (an O-grid with the outer patch "overset") is
/// component k + 1 with the case's priority; walls_G[k + 1] is body k's wall at t = 0.
struct CaseComposite {
  HifiCase hifi_case;
  Mesh reference;
  std::vector<int> block_component;
  std::vector<OversetComponent> components;
  std::vector<Polygon> walls_G;  ///< per component (an empty polygon for the background)
};

/// `overrides`: `key=value` assignments applied to the case first (as `panto run --set`).
inline CaseComposite overset_case_composite(const std::filesystem::path& case_toml,
                                            const std::vector<std::string>& overrides = {}) {
  Config config = Config::from_file(case_toml);
  for (const auto& o : overrides) config.apply_override(o);
  CaseComposite out;
  out.hifi_case = HifiCase::from_config(config.root(), config);
  const HifiCase& c = out.hifi_case;
  std::vector<StructuredBlock> blocks = c.blocks;
  out.block_component.assign(blocks.size(), 0);
  out.components = {{"background", 0}};
  out.walls_G = {Polygon{}};
  for (std::size_t k = 0; k < c.bodies.size(); ++k) {
    const BodyGrid& b = c.bodies[k];
    OGridOptions opt;
    opt.name = b.name;
    opt.wall_patch = b.name;
    opt.farfield_patch = "overset";
    blocks.push_back(o_grid(b.polygon, b.cells_around, b.cells_radial, b.first_cell_height_m, b.outer_radius_m, opt).block);
    out.block_component.push_back(int(k) + 1);
    out.components.push_back({b.name, b.priority});
    out.walls_G.push_back(b.polygon);
  }
  out.reference = assemble_mesh(blocks);
  return out;
}

}  // namespace panto::hifi::testing
