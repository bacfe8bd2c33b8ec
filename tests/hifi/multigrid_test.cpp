#include "hifi/linalg/multigrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>


#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/grid/mesh.h"
#include "hifi/overset/overset.h"
#include "hifi/grid/polygon.h"
#include "hifi/linalg/pressure_solver.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

CsrMatrix to_csr(const Mesh& m, const FaceMatrix& F) {
  const RowPattern rows = RowPattern::of(m);
  CsrMatrix A = rows.matrix();
  A.diag = F.diag;
  rows.gather(F.off, F.off, A);
  return A;
}

std::vector<double> random_vector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (auto& x : v) x = u(rng);
  return v;
}

TEST(Multigrid, VCycleIsASymmetricPreconditioner) {
  // CG needs M⁻¹ symmetric: (M⁻¹a)·b = a·(M⁻¹b) to round-off.
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, 48, 40, {"w", "e", "s", "n"})});
  const CsrMatrix A = to_csr(m, testing::dirichlet_laplacian(m));
  AggregationMultigrid mg;
  mg.setup(A);
  EXPECT_GE(mg.levels(), 3);
  const auto a = random_vector(A.n, 1), b = random_vector(A.n, 2);
  std::vector<double> Ma(a.size()), Mb(b.size());
  mg.apply(a.data(), Ma.data());
  mg.apply(b.data(), Mb.data());
  const double l = deterministic_dot(Ma.data(), b.data(), A.n), r = deterministic_dot(a.data(), Mb.data(), A.n);
  EXPECT_NEAR(l, r, 1e-12 * std::abs(l));
}

TEST(Multigrid, AggregatesHoldAboutFourCells) {
  // Two pairwise passes per level: each level has at most 1/2.5 of the cells of the one above.
  const Mesh m = assemble_mesh({testing::uniform_block(0, 2, 0, 1, 64, 32, {"w", "e", "s", "n"})});
  const CsrMatrix A = to_csr(m, testing::dirichlet_laplacian(m));
  AggregationMultigrid mg;
  mg.setup(A);
  const auto sizes = mg.level_sizes();
  ASSERT_GE(sizes.size(), 3u);
  EXPECT_EQ(sizes[0], 64 * 32);
  for (std::size_t l = 1; l < sizes.size(); ++l) EXPECT_LT(sizes[l], sizes[l - 1] / 2.5) << "level " << l;
}

int cg_iterations(const Mesh& m, PressureSolverSettings s) {
  const FaceMatrix A = testing::dirichlet_laplacian(m);
  PressureSolver solver(m, s);
  std::vector<double> b = random_vector(m.n_cells, 7), x(std::size_t(m.n_cells), 0.0);
  const LinearSolveReport r = solver.solve(A, b, x, 1e-8);
  EXPECT_TRUE(r.converged);
  return r.iterations;
}

TEST(Multigrid, IterationsGrowSlowlyWithTheGrid) {
  // Unsmoothed aggregation with the K-cycle: iterations to 1e-8 stay flat (measured 11, 12,
  // 12 for 32², 64², 128²; the plain V-cycle took 16, 23, 34); a plain CG would double them
  // with every refinement.
  int prev = 0;
  for (int n : {32, 64, 128}) {
    const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, n, n, {"w", "e", "s", "n"})});
    const int it = cg_iterations(m, {});
    std::printf("Poisson %d²: %d iterations\n", n, it);
    EXPECT_LE(it, 20) << n << "²";
    if (prev) {
      EXPECT_LT(it, 1.4 * prev) << n << "²";
    }
    prev = it;
  }
}

TEST(Multigrid, StretchedOGridConvergesLikeAUniformGrid) {
  // Boundary-layer cells of aspect ratio ~ 500 and a far field 40 sizes across: measured 42
  // iterations to 1e-8 with the V-cycle, 21 with the K-cycle (37 and 21 with the greedy
  // matching).
  const OGrid g = o_grid(Polygon::square(1.0, {0, 0}), 128, 96, 1e-3, 20.0);
  const Mesh m = assemble_mesh({g.block});
  PressureSolverSettings vs;
  vs.k_cycle = false;
  const int v = cg_iterations(m, vs);
  const int kc = cg_iterations(m, {});
  std::printf("O-grid 128 x 96: %d iterations (V-cycle), %d (K-cycle)\n", v, kc);
  EXPECT_LE(v, 45);
  EXPECT_LE(kc, 25);
  EXPECT_LT(kc, v);
}

TEST(Multigrid, StretchedCartesianBackgroundConverges) {
  // The background of the overset benchmark (studies/cylinder_re100_overset): 200 × 140 cells
  // over 75 × 50 m, clustered to 0.07 m about x = y = 0, so that bands of cells of aspect
  // ratio up to ~ 25 cross the domain. Measured 20 iterations to 1e-8 from a random
  // right-hand side (22 with the greedy matching) against 12 on a uniform grid of the same
  // cells, and 21 on the O-grid of
  // aspect ratio 500 above: the stretched Cartesian bands are where the aggregation is weakest,
  // and why the overset pressure solve takes more iterations than the single grid's
  // (docs/PERFORMANCE.md, "Where the rest goes"). The bound guards against regressions; an
  // aggregation that brings this case towards the uniform grid's count is the next gain.
  const Mesh bg = assemble_mesh({testing::overset_benchmark_background()});
  const Mesh uni = assemble_mesh({testing::uniform_block(-25, 50, -25, 25, 200, 140, {"w", "e", "s", "n"})});
  const int it_bg = cg_iterations(bg, {}), it_uni = cg_iterations(uni, {});
  std::printf("stretched background 200 x 140: %d iterations, uniform 200 x 140: %d\n", it_bg, it_uni);
  EXPECT_LE(it_bg, 25);
  EXPECT_LE(it_uni, 15);
}

TEST(Multigrid, CompactAggregatesConvergeFasterOnStretchedGrids) {
  // The same grids with compact_aggregates, both with the greedy matching: measured 19
  // iterations on the background (22 without), 19 on the O-grid of aspect ratio 500 (21), 12
  // on the uniform grid (12).
  PressureSolverSettings compact, strongest;
  compact.compact_aggregates = true;
  strongest.compact_aggregates = false;
  compact.dominant_matching = strongest.dominant_matching = false;
  const Mesh bg = assemble_mesh({testing::overset_benchmark_background()});
  const Mesh og = assemble_mesh({o_grid(Polygon::square(1.0, {0, 0}), 128, 96, 1e-3, 20.0).block});
  const Mesh uni = assemble_mesh({testing::uniform_block(-25, 50, -25, 25, 200, 140, {"w", "e", "s", "n"})});
  const int bg0 = cg_iterations(bg, strongest), bg1 = cg_iterations(bg, compact);
  const int og0 = cg_iterations(og, strongest), og1 = cg_iterations(og, compact);
  const int uni0 = cg_iterations(uni, strongest), uni1 = cg_iterations(uni, compact);
  std::printf("strongest / compact: background %d / %d, O-grid %d / %d, uniform %d / %d\n", bg0, bg1, og0, og1, uni0,
              uni1);
  EXPECT_LE(bg1, bg0 - 2);
  EXPECT_LE(og1, og0 - 1);
  EXPECT_LE(uni1, uni0);
}

TEST(Multigrid, DominantMatchingMakesRegularCoarseLevels) {
  // The overset benchmark's stretched background: the greedy matching in index order starts
  // each row's pairs where it first finds a free cell, so the 4 × 1 strips of the second pass
  // lie like bricks (measured 5.41, 5.73, 5.84 off-diagonal entries per row on levels 1–3);
  // locally dominant pairs start every row from the same strongest coupling (4.04, 4.23,
  // 4.53) and take 20 CG iterations to 1e-8 against 22. On the uniform grid both make
  // 2 × 2 aggregates (3.95, 3.90, 3.86) and take 12.
  const Mesh bg = assemble_mesh({testing::overset_benchmark_background()});
  const CsrMatrix A = to_csr(bg, testing::dirichlet_laplacian(bg));
  MultigridSettings greedy, dominant;
  greedy.dominant_matching = false;
  dominant.dominant_matching = true;
  AggregationMultigrid mg_greedy(greedy), mg_dominant(dominant);
  mg_greedy.setup(A);
  mg_dominant.setup(A);
  const auto eg = mg_greedy.level_entries_per_row(), ed = mg_dominant.level_entries_per_row();
  ASSERT_GE(eg.size(), 4u);
  ASSERT_GE(ed.size(), 4u);
  std::printf("entries per row, levels 1-3: greedy %.2f %.2f %.2f, dominant %.2f %.2f %.2f\n", eg[1], eg[2], eg[3],
              ed[1], ed[2], ed[3]);
  for (int l = 1; l <= 3; ++l) {
    EXPECT_LE(ed[std::size_t(l)], 4.7) << "level " << l;
    EXPECT_LT(ed[std::size_t(l)], eg[std::size_t(l)] - 0.8) << "level " << l;
  }
  // coarsening as fast: about four cells per aggregate and level
  EXPECT_LE(mg_dominant.level_sizes()[1], 0.26 * A.n);
  PressureSolverSettings sg, sd;
  sg.dominant_matching = false;
  sd.dominant_matching = true;
  const int it_g = cg_iterations(bg, sg), it_d = cg_iterations(bg, sd);
  std::printf("CG iterations to 1e-8: greedy %d, dominant %d\n", it_g, it_d);
  EXPECT_LE(it_d, it_g - 1);
}

TEST(Multigrid, OversetCompositeConvergesLikeItsGrids) {
  // The overset benchmark's grids (studies/cylinder_re100_overset: an O-grid 128 × 40 to
  // r = 1.5 D over the stretched 200 × 140 background), the Dirichlet Laplacian of each, from
  // zero to 1e-8 for a random right-hand side, with the flow solver's overset system: receptor
  // rows implicit and scaled, coarse levels from the geometric stand-in (κ 0.5), FGMRES.
  // Measured 21 iterations against the background's 20 and the body grid's 19 alone (CG; with
  // the greedy matching 22 against 22 and 19). The same with Dirichlet values on the outlet
  // alone, with face coefficients weighted by a flow step's V / a_P, or with random values in
  // the receptor rows: 21–23. So the composite system as such is not what makes the flow runs'
  // overset pressure solve take more iterations than the single grid's (docs/PERFORMANCE.md,
  // "Where the rest goes"); this is the quick place to try what does.
  const StructuredBlock bg_block = testing::overset_benchmark_background();
  const Polygon circle = testing::overset_benchmark_wall();
  const CompositeMesh cm = composite_mesh({{bg_block}, {testing::overset_benchmark_body()}});
  const Mesh& m = cm.mesh;
  const OversetAssembler assembler(m, cm.block_component, {{"background", 0}, {"body", 1}});
  const OversetAssembly a = assembler.assemble(m, {{}, {circle}});
  ASSERT_TRUE(a.orphans.empty());

  const FaceMatrix F = testing::dirichlet_laplacian(m);
  CsrMatrix Ap = to_csr(m, F), Ao;
  with_overset_rows(Ap, a, Ao);
  OversetCoarseOperator S;
  S.build(m, a);
  S.fill_geometric(m, kOversetLinkFactor);
  PressureSolverSettings ps;
  ps.compact_aggregates = false;  // the overset grids' default
  PressureSolver solver(m, ps);
  solver.set_overset_operator(S.matrix());
  S.fill(F.off, F.diag, kOversetLinkFactor);
  S.scale_receptor_rows(Ao);
  const Colouring colours = greedy_colouring_nonsymmetric(Ao);
  std::vector<double> b = random_vector(m.n_cells, 7), x(std::size_t(m.n_cells), 0.0);
  for (int c = 0; c < m.n_cells; ++c)
    if (a.type[std::size_t(c)] != CellType::field) b[std::size_t(c)] = 0;
  const LinearSolveReport r = solver.solve_nonsymmetric(Ao, &S.matrix(), b, x, 1e-8, nullptr, &colours);
  EXPECT_TRUE(r.converged);

  const int it_bg = cg_iterations(assemble_mesh({bg_block}), ps);
  const int it_body = cg_iterations(assemble_mesh({testing::overset_benchmark_body("farfield")}), ps);
  std::printf("overset composite: %d FGMRES iterations; the background alone %d, the body grid alone %d (CG)\n",
              r.iterations, it_bg, it_body);
  EXPECT_LE(r.iterations, std::max(it_bg, it_body) + 3);
  EXPECT_LE(it_bg, 25);
  EXPECT_LE(it_body, 25);
}

TEST(Multigrid, KeptAggregatesFollowAMovingBody) {
  // The overset benchmark's grids with the body moved 0.02 m a step (five background cells
  // in 20 steps, cells changing type at most steps): a hierarchy set up keeping the last
  // one's aggregates (setup_keeping_aggregates, chained over all steps) against one matched
  // afresh each step, on the Dirichlet Laplacian to 1e-8: measured 455 FGMRES iterations in
  // the 21 steps against 441 (3 % more, kept 20 set-ups running: the flow solver matches afresh
  // every 16th), at most 2 more in a step. A hierarchy made from the kept aggregates (what a
  // restarted run does) is the same bit for bit.
  const Polygon circle = testing::overset_benchmark_wall();
  const CompositeMesh cm =
      composite_mesh({{testing::overset_benchmark_background()}, {testing::overset_benchmark_body()}});
  Mesh m = cm.mesh;
  const OversetAssembler assembler(m, cm.block_component, {{"background", 0}, {"body", 1}});
  PressureSolverSettings ps;
  ps.compact_aggregates = false;
  PressureSolver kept(m, ps), fresh(m, ps);
  OversetAssembly a = assembler.assemble(m, {{}, {circle}});
  OversetCoarseOperator S;
  int changed_steps = 0, worst = -100, sum_kept = 0, sum_fresh = 0;
  for (int step = 0; step <= 20; ++step) {
    Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
    X.translation() = Eigen::Vector2d(0.0, 0.02 * step);
    move_component(cm.mesh, cm.block_component, 1, X, m);
    const OversetAssembly next = assembler.assemble(m, {{}, {transformed(circle, X)}}, &a);
    ASSERT_TRUE(next.orphans.empty());
    changed_steps += next.type != a.type;
    a = next;
    S.build(m, a);
    S.fill_geometric(m, kOversetLinkFactor);
    kept.set_overset_operator(S.matrix(), /*keep_aggregates=*/step > 0);
    fresh.set_overset_operator(S.matrix());
    const FaceMatrix F = testing::dirichlet_laplacian(m);
    CsrMatrix Ap = to_csr(m, F), Ao;
    with_overset_rows(Ap, a, Ao);
    S.fill(F.off, F.diag, kOversetLinkFactor);
    S.scale_receptor_rows(Ao);
    const Colouring colours = greedy_colouring_nonsymmetric(Ao);
    std::vector<double> b = random_vector(m.n_cells, 7);
    for (int c = 0; c < m.n_cells; ++c)
      if (a.type[std::size_t(c)] != CellType::field) b[std::size_t(c)] = 0;
    std::vector<double> xk(b.size(), 0.0), xf(b.size(), 0.0);
    const LinearSolveReport rk = kept.solve_nonsymmetric(Ao, &S.matrix(), b, xk, 1e-8, nullptr, &colours);
    const LinearSolveReport rf = fresh.solve_nonsymmetric(Ao, &S.matrix(), b, xf, 1e-8, nullptr, &colours);
    EXPECT_TRUE(rk.converged && rf.converged) << "step " << step;
    worst = std::max(worst, rk.iterations - rf.iterations);
    sum_kept += rk.iterations;
    sum_fresh += rf.iterations;
  }
  std::printf("kept aggregates over 21 steps (%d with type changes): %d FGMRES iterations against %d matched, "
              "at most %d more in a step\n", changed_steps, sum_kept, sum_fresh, worst);
  EXPECT_GE(changed_steps, 10);
  EXPECT_LE(worst, 2);

  // the kept hierarchy again from its aggregates: the same preconditioner, bit for bit
  MultigridSettings ms;
  AggregationMultigrid chained(ms), restored(ms);
  chained.setup(S.matrix());
  chained.setup_keeping_aggregates(S.matrix());
  restored.setup_with_aggregates(S.matrix(), chained.aggregates());
  EXPECT_EQ(restored.level_sizes(), chained.level_sizes());
  const auto r = random_vector(S.matrix().n, 3);
  std::vector<double> z1(r.size()), z2(r.size());
  chained.apply(r.data(), z1.data());
  restored.apply(r.data(), z2.data());
  EXPECT_TRUE(z1 == z2);
  EXPECT_THROW(restored.setup_with_aggregates(S.matrix(), {std::vector<int>(5, 0)}), std::invalid_argument);
}

TEST(Multigrid, ResultsDoNotDependOnTheThreadCount) {
  const OGrid g = o_grid(Polygon::square(1.0, {0, 0}), 96, 64, 1e-3, 20.0);
  const Mesh m = assemble_mesh({g.block});
  const FaceMatrix A = testing::dirichlet_laplacian(m);
  std::vector<std::vector<double>> x;
  for (int threads : {1, 2, 3}) {
    set_solver_threads(threads);
    PressureSolver solver(m, {});
    std::vector<double> b = random_vector(m.n_cells, 3), xi(std::size_t(m.n_cells), 0.0);
    solver.solve(A, b, xi, 1e-10);
    x.push_back(xi);
  }
  set_solver_threads(1);
  EXPECT_EQ(x[0], x[1]);  // bit for bit: fixed row chunks and chunk-ordered sums
  EXPECT_EQ(x[0], x[2]);
}

}  // namespace
}  // namespace panto::hifi
