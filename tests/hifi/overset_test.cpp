#include "hifi/overset/overset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <Eigen/SparseLU>

#include "core/error.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

using testing::pose;

const std::vector<OversetComponent> kTwoComponents = {{"background", 0}, {"body", 1}};

// A Cartesian background and a circle's O-grid, the body moved to X_WG.
struct Scene {
  CompositeMesh reference;
  Mesh mesh;
  Polygon wall_G;
  Scene(int n_background, double half_width_m, double r0_m, double r1_m, int n_around, int n_radial,
        const Eigen::Isometry2d& X_WG = Eigen::Isometry2d::Identity()) {
    const auto background = testing::uniform_block(-half_width_m, half_width_m, -half_width_m, half_width_m,
                                                   n_background, n_background,
                                                   {"farfield", "farfield", "farfield", "farfield"}, "background");
    const auto body = testing::polar_block(Vec::Zero(), r0_m, r1_m, n_around, n_radial);
    reference = composite_mesh({{background}, {body}});
    mesh = reference.mesh;
    wall_G = testing::wall_polygon(body);
    move(X_WG);
  }
  void move(const Eigen::Isometry2d& X_WG) {
    move_component(reference.mesh, reference.block_component, 1, X_WG, mesh);
    X = X_WG;
  }
  std::vector<std::vector<Polygon>> walls() const { return {{}, {transformed(wall_G, X)}}; }
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
};

int component_of(const Scene& s, int cell) {
  return cell < s.mesh.block_offset[1] ? 0 : 1;
}

// Independent check of a donor: the receptor centre lies in the donor cell's quadrilateral.
bool cell_contains(const Mesh& mesh, int cell, const Vec& p) {
  const int b = cell < mesh.block_offset[1] ? 0 : 1;
  const auto& B = mesh.blocks[std::size_t(b)];
  const int local = cell - mesh.block_offset[std::size_t(b)];
  const int i = local % B.ni, j = local / B.ni;
  Polygon q;
  q.points = {B.node(i, j), B.node(i + 1, j), B.node(i + 1, j + 1), B.node(i, j + 1)};
  return q.contains(p);
}

TEST(Overset, HoleCuttingOfACircleOGridOverACartesianBackground) {
  const Scene s(64, 1.0, 0.2, 0.6, 96, 24, pose(0.031, -0.017, 0.2));
  const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents);
  const OversetAssembly a = assembler.assemble(s.mesh, s.walls());
  const Polygon wall = s.walls()[1][0];
  int background_holes_outside_wall = 0;
  for (int c = 0; c < s.mesh.n_cells; ++c) {
    if (component_of(s, c) == 0 && wall.contains(s.mesh.C[std::size_t(c)])) {
      EXPECT_EQ(a.type[std::size_t(c)], CellType::hole) << "background cell " << c << " inside the body";
    }
    if (component_of(s, c) == 0 && a.type[std::size_t(c)] == CellType::hole && !wall.contains(s.mesh.C[std::size_t(c)]))
      ++background_holes_outside_wall;
    if (component_of(s, c) == 1) {
      EXPECT_NE(a.type[std::size_t(c)], CellType::hole);
    }
  }
  // Overlap minimisation: the background does not solve where the body grid is well inside.
  EXPECT_GT(background_holes_outside_wall, 0);
  // The body's two outer layers are fringe, its inner layers field.
  const auto& body = s.mesh.blocks[1];
  for (int i = 0; i < body.ni; ++i) {
    EXPECT_EQ(a.type[std::size_t(s.mesh.cell_index(1, i, body.nj - 1))], CellType::fringe);
    EXPECT_EQ(a.type[std::size_t(s.mesh.cell_index(1, i, body.nj - 2))], CellType::fringe);
    EXPECT_EQ(a.type[std::size_t(s.mesh.cell_index(1, i, 0))], CellType::field);
  }
  EXPECT_TRUE(a.orphans.empty());
  EXPECT_EQ(a.stats.n_orphan, 0);
  EXPECT_EQ(int(a.receptor.size()), a.stats.n_fringe);
  EXPECT_EQ(a.stats.n_interpolated_donors, 0);
  EXPECT_EQ(a.stats.n_field + a.stats.n_fringe + a.stats.n_hole, s.mesh.n_cells);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const int r = a.receptor[k];
    EXPECT_EQ(a.type[std::size_t(r)], CellType::fringe);
    EXPECT_NE(a.donor_component[k], component_of(s, r));
    EXPECT_TRUE(cell_contains(s.mesh, a.donor_cell[k], s.mesh.C[std::size_t(r)])) << "receptor " << r;
    for (int t = a.stencil_offset[k]; t < a.stencil_offset[k + 1]; ++t)
      EXPECT_EQ(a.type[std::size_t(a.stencil_cell[std::size_t(t)])], CellType::field);
  }
  // Codes for output files.
  const auto codes = a.type_codes();
  for (int c = 0; c < s.mesh.n_cells; ++c) EXPECT_EQ(codes[std::size_t(c)], int(a.type[std::size_t(c)]));
}

// Bilinear and least-squares weights: Σ w = 1 and linear fields exact to round-off. Without
// overlap minimisation the background fringe lies against the wall, where the donors' centre
// quadrilaterals end and least-squares weights are used.
TEST(Overset, WeightsAreAPartitionOfUnityAndReproduceLinearFields) {
  const Scene s(48, 1.0, 0.2, 0.6, 80, 20, pose(-0.043, 0.029, 0.7));
  for (bool minimise : {true, false}) {
    OversetOptions options;
    options.minimise_overlap = minimise;
    const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents, options);
    const OversetAssembly a = assembler.assemble(s.mesh, s.walls());
    EXPECT_TRUE(a.orphans.empty());
    if (!minimise) {
      EXPECT_GT(a.stats.n_least_squares, 0);
    }
    auto linear = [](const Vec& x) { return 3.0 + 2.0 * x.x() - 5.0 * x.y(); };
    std::vector<double> phi(std::size_t(s.mesh.n_cells));
    for (int c = 0; c < s.mesh.n_cells; ++c) phi[std::size_t(c)] = linear(s.mesh.C[std::size_t(c)]);
    for (std::size_t k = 0; k < a.receptor.size(); ++k) {
      double sum_w = 0, value = 0;
      for (int t = a.stencil_offset[k]; t < a.stencil_offset[k + 1]; ++t) {
        sum_w += a.stencil_weight[std::size_t(t)];
        value += a.stencil_weight[std::size_t(t)] * phi[std::size_t(a.stencil_cell[std::size_t(t)])];
      }
      EXPECT_NEAR(sum_w, 1.0, 1e-13);
      // |φ| ≤ 10 here; a few ulps of the terms.
      EXPECT_NEAR(value, linear(s.mesh.C[std::size_t(a.receptor[k])]), 1e-12);
    }
    // interpolate() writes the same values into the receptors.
    std::vector<double> psi = phi;
    for (int r : a.receptor) psi[std::size_t(r)] = 1e3;
    a.interpolate(psi);
    for (int r : a.receptor) EXPECT_NEAR(psi[std::size_t(r)], phi[std::size_t(r)], 1e-12);
  }
}

TEST(Overset, DonorsWalkedFromThePreviousStepMatchAFullSearch) {
  Scene s(64, 1.0, 0.2, 0.6, 96, 24, pose(0.0, 0.0, 0.0));
  const OversetAssembler walker(s.mesh, s.reference.block_component, kTwoComponents);
  OversetOptions full_options;
  full_options.walk = false;
  const OversetAssembler searcher(s.mesh, s.reference.block_component, kTwoComponents, full_options);
  OversetAssembly previous = walker.assemble(s.mesh, s.walls());
  for (int step = 1; step <= 5; ++step) {
    // Irrational-looking offsets keep receptor centres off donor edges (no ties to break).
    s.move(pose(0.01237 * step, -0.00713 * step, 0.0531 * step));
    const OversetAssembly walked = walker.assemble(s.mesh, s.walls(), &previous);
    const OversetAssembly fresh = searcher.assemble(s.mesh, s.walls());
    EXPECT_EQ(fresh.stats.n_walks, 0);
    EXPECT_GT(walked.stats.n_walks, 0);
    EXPECT_LE(walked.stats.max_walk_steps, 4);  // one step moves the body by less than a cell
    ASSERT_EQ(walked.type, fresh.type);
    ASSERT_EQ(walked.receptor, fresh.receptor);
    EXPECT_EQ(walked.donor_cell, fresh.donor_cell);
    EXPECT_EQ(walked.stencil_cell, fresh.stencil_cell);
    ASSERT_EQ(walked.stencil_weight.size(), fresh.stencil_weight.size());
    for (std::size_t t = 0; t < walked.stencil_weight.size(); ++t)
      EXPECT_NEAR(walked.stencil_weight[t], fresh.stencil_weight[t], 1e-14);
    EXPECT_TRUE(walked.orphans.empty());
    previous = walked;
  }
}

TEST(Overset, OrphansAreReportedWhenTheBodyGridIsTooThinToOverlap) {
  // Two body layers, both fringe, inside one background cell width: nothing can donate.
  const Scene s(16, 1.0, 0.2, 0.23, 48, 2, pose(0.013, 0.021, 0));
  const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents);
  const OversetAssembly a = assembler.assemble(s.mesh, s.walls());
  ASSERT_FALSE(a.orphans.empty());
  EXPECT_EQ(a.stats.n_orphan, int(a.orphans.size()));
  EXPECT_EQ(int(a.orphans.size() + a.receptor.size()), a.stats.n_fringe);
  for (const auto& o : a.orphans) {
    EXPECT_EQ(a.type[std::size_t(o.cell)], CellType::fringe);
    EXPECT_EQ(o.x_m, s.mesh.C[std::size_t(o.cell)]);
    EXPECT_EQ(std::count(a.receptor.begin(), a.receptor.end(), o.cell), 0);
  }
}

TEST(Overset, BadInputIsRejected) {
  const Scene s(16, 1.0, 0.2, 0.6, 32, 8);
  EXPECT_THROW(OversetAssembler(s.mesh, {0}, kTwoComponents), InputError);
  EXPECT_THROW(OversetAssembler(s.mesh, {0, 2}, kTwoComponents), InputError);
  OversetOptions options;
  options.fringe_layers = 0;
  EXPECT_THROW(OversetAssembler(s.mesh, s.reference.block_component, kTwoComponents, options), InputError);
  const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents);
  EXPECT_THROW(assembler.assemble(s.mesh, {{}}), InputError);
  // Blocks of two components glued through a shared unnamed side.
  const auto a = testing::uniform_block(0, 1, 0, 1, 2, 2, {"w", "", "s", "n"}, "a");
  const auto b = testing::uniform_block(1, 2, 0, 1, 2, 2, {"", "e", "s", "n"}, "b");
  EXPECT_THROW(composite_mesh({{a}, {b}}), InputError);
}

// ---------------------------------------------------------------------------------------------
// Overset Poisson manufactured solution: −∇²φ = f with φ = sin(2.1x + 0.4) cos(1.7y − 0.2) + 0.3xy
// on [−1.2, 1.2]² minus a circle of radius 0.25, Dirichlet φ on the outer boundary and on the
// wall. Two-point finite-volume Laplacian on each grid (both are orthogonal), receptor rows
// implicit in the same sparse system.

double exact(const Vec& x) { return std::sin(2.1 * x.x() + 0.4) * std::cos(1.7 * x.y() - 0.2) + 0.3 * x.x() * x.y(); }
double source(const Vec& x) { return (2.1 * 2.1 + 1.7 * 1.7) * std::sin(2.1 * x.x() + 0.4) * std::cos(1.7 * x.y() - 0.2); }

struct MmsResult {
  double l2 = 0, linf = 0;
  OversetStats stats;
};

MmsResult poisson_mms(int level, const Eigen::Isometry2d& X_WG) {
  const Scene s(40 * level, 1.2, 0.2, 1.0, 64 * level, 24 * level, X_WG);
  const Mesh& m = s.mesh;
  OversetOptions options;
  // The overlap is then a fixed physical width at all three levels (the cell-count bound
  // governs below 0.55 on the coarsest); with a width of a few cells the coupled solution
  // converges at first order only (docs/overset.md).
  options.overlap_fraction = 0.6;
  const OversetAssembler assembler(m, s.reference.block_component, kTwoComponents, options);
  const OversetAssembly a = assembler.assemble(m, s.walls());
  EXPECT_TRUE(a.orphans.empty());
  EXPECT_EQ(a.stats.n_interpolated_donors, 0);
  const auto field = [&](int c) { return a.type[std::size_t(c)] == CellType::field; };

  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m.n_cells);
  for (int f = 0; f < m.n_faces(); ++f) {
    const int P = m.owner[std::size_t(f)], N = m.neighbour[std::size_t(f)];
    const double coeff = m.Sf[std::size_t(f)].squaredNorm() / m.Sf[std::size_t(f)].dot(m.d[std::size_t(f)]);
    for (auto [row, other] : {std::pair{P, N}, std::pair{N, P}}) {
      if (!field(row)) continue;
      EXPECT_NE(a.type[std::size_t(other)], CellType::hole) << "field cell " << row << " next to a hole";
      triplets.emplace_back(row, row, coeff);
      triplets.emplace_back(row, other, -coeff);
    }
  }
  for (const auto& patch : m.patches) {
    if (patch.name == "overset") continue;
    for (std::size_t k = 0; k < patch.size(); ++k) {
      const int P = patch.cell[k];
      if (!field(P)) continue;
      const double coeff = patch.Sf[k].squaredNorm() / patch.Sf[k].dot(patch.Cf[k] - m.C[std::size_t(P)]);
      triplets.emplace_back(P, P, coeff);
      rhs(P) += coeff * exact(patch.Cf[k]);
    }
  }
  for (int c = 0; c < m.n_cells; ++c)
    if (field(c)) rhs(c) += source(m.C[std::size_t(c)]) * m.V[std::size_t(c)];
  a.append_rows(triplets, rhs);
  Eigen::SparseMatrix<double> A(m.n_cells, m.n_cells);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXd phi = lu.solve(rhs);

  MmsResult r;
  double volume = 0;
  for (int c = 0; c < m.n_cells; ++c) {
    if (!field(c)) continue;
    const double e = phi(c) - exact(m.C[std::size_t(c)]);
    r.l2 += m.V[std::size_t(c)] * e * e;
    volume += m.V[std::size_t(c)];
    r.linf = std::max(r.linf, std::abs(e));
  }
  r.l2 = std::sqrt(r.l2 / volume);
  r.stats = a.stats;
  return r;
}

void expect_second_order(const Eigen::Isometry2d& X_WG, const char* label) {
  const MmsResult r1 = poisson_mms(1, X_WG), r2 = poisson_mms(2, X_WG), r4 = poisson_mms(4, X_WG);
  const double p12 = std::log2(r1.l2 / r2.l2), p24 = std::log2(r2.l2 / r4.l2);
  std::cout << label << ": L2 " << r1.l2 << " " << r2.l2 << " " << r4.l2 << " (orders " << p12 << ", " << p24
            << "), Linf " << r1.linf << " " << r2.linf << " " << r4.linf << " (orders " << std::log2(r1.linf / r2.linf)
            << ", " << std::log2(r2.linf / r4.linf) << ")\n";
  // Gate 1 of the verification plan: second order with linear interpolation.
  EXPECT_GE(p12, 1.8);
  EXPECT_GE(p24, 1.8);
}

TEST(Overset, PoissonManufacturedSolutionIsSecondOrder) { expect_second_order(pose(0, 0, 0), "aligned"); }

TEST(Overset, PoissonManufacturedSolutionIsSecondOrderWithAMovedBodyGrid) {
  expect_second_order(pose(0.0731, -0.0412, 0.3), "moved");
}

// Re-assembly of a ~30 000-cell composite moving a little each step (the walk seeded by the
// previous donors) finds a donor cell for every receptor, none of them a receptor itself. Its
// cost is a benchmark: BM_ReassemblyTurningBody (bench/hifi/overset_step_bench.cpp), the
// same grids and motion.
TEST(Overset, ReassemblyOfAMovingThirtyThousandCellCompositeFindsEveryDonor) {
  Scene s(150, 1.5, 0.25, 0.75, 256, 32);
  const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents);
  OversetAssembly a = assembler.assemble(s.mesh, s.walls());
  const int steps = 20;
  for (int step = 1; step <= steps; ++step) {
    s.move(pose(0.003 * step, 0.05 * std::sin(0.3 * step), 0.01 * step));
    a = assembler.assemble(s.mesh, s.walls(), &a);
    EXPECT_TRUE(a.orphans.empty()) << "step " << step;
    EXPECT_EQ(a.stats.n_interpolated_donors, 0) << "step " << step;
    EXPECT_GT(a.stats.n_walks, 0) << "step " << step;
  }
  EXPECT_GT(a.stats.n_fringe, 0);
  EXPECT_GT(a.stats.n_hole, 0);
}

TEST(Overset, ColouringOfAMovingBodySeparatesEveryCoupling) {
  // overset_colouring repairs the mesh's colouring where a receptor reads a donor of its
  // colour; greedy_colouring_nonsymmetric colours A + Aᵀ afresh. Both must leave no row of a
  // group reading another row of it, for every pose of a body that moves and turns.
  Scene s(60, 1.5, 0.25, 0.75, 96, 12);
  const OversetAssembler assembler(s.mesh, s.reference.block_component, kTwoComponents);
  const RowPattern rows = RowPattern::of(s.mesh);
  const Colouring mesh_groups = greedy_colouring(rows.matrix());
  std::vector<int> mesh_colour(std::size_t(s.mesh.n_cells), -1);
  for (int g = 0; g < mesh_groups.groups(); ++g)
    for (int q = mesh_groups.group_start[std::size_t(g)]; q < mesh_groups.group_start[std::size_t(g) + 1]; ++q)
      mesh_colour[std::size_t(mesh_groups.rows[std::size_t(q)])] = g;
  OversetAssembly a = assembler.assemble(s.mesh, s.walls());
  int repaired = 0;
  for (int step = 0; step <= 12; ++step) {
    s.move(pose(0.011 * step, 0.04 * std::sin(0.5 * step), 0.03 * step));
    a = assembler.assemble(s.mesh, s.walls(), &a);
    ASSERT_TRUE(a.orphans.empty());
    const FaceMatrix F = testing::dirichlet_laplacian(s.mesh);
    CsrMatrix M = rows.matrix(), A;
    M.diag = F.diag;
    rows.gather(F.off, F.off, M);
    with_overset_rows(M, a, A);
    const Colouring g = overset_colouring(A, a, rows, mesh_colour);
    const Colouring greedy = greedy_colouring_nonsymmetric(A);
    std::vector<int> colour(std::size_t(A.n), -1);
    for (int c = 0; c < g.groups(); ++c)
      for (int q = g.group_start[std::size_t(c)]; q < g.group_start[std::size_t(c) + 1]; ++q) {
        ASSERT_EQ(colour[std::size_t(g.rows[std::size_t(q)])], -1) << "row in two groups";
        colour[std::size_t(g.rows[std::size_t(q)])] = c;
      }
    int conflicts = 0;
    for (int i = 0; i < A.n; ++i) {
      ASSERT_GE(colour[std::size_t(i)], 0) << "row " << i << " in no group";
      for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k)
        conflicts += A.col[std::size_t(k)] != i && colour[std::size_t(A.col[std::size_t(k)])] == colour[std::size_t(i)];
    }
    EXPECT_EQ(conflicts, 0) << "step " << step;
    EXPECT_LE(g.groups(), greedy.groups() + 2) << "step " << step;
    repaired += g.groups() > mesh_groups.groups();  // receptors that took colours of their own
  }
  EXPECT_GT(repaired, 0);  // the repair was exercised
}

}  // namespace
}  // namespace panto::hifi
