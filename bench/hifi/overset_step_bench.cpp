// The overset parts of a moving body's step, one at a time, on the grids of the overset
// benchmark (studies/cylinder_re100_overset: the body's O-grid 128 × 40 over the stretched
// 200 × 140 background, 33 120 cells), the body moving 0.0043 m a step (the moving spring
// case's 0.21 m/s at Δt 0.02 s): each iteration is one step of a sequence of 40, so the donor
// walks, type changes and hierarchy reuse are those of a moving body.
//   BM_Reassembly            moving the body grid and the overset assembly (hole cutting, donors)
//   BM_StandInBuild          OversetCoarseOperator::build + fill_geometric (the stand-in's pattern)
//   BM_Colouring/0           overset_colouring (the mesh's colours repaired at receptors)
//   BM_Colouring/1           greedy_colouring_nonsymmetric (A + Aᵀ coloured afresh)
//   BM_HierarchySetup/0      AggregationMultigrid::setup of the stand-in (matching)
//   BM_HierarchySetup/1      setup_keeping_aggregates, chained from step to step
//   BM_ReassemblyTurningBody reassembly of a circle's O-grid 256 × 32 (r 0.25–0.75 m) over a
//                            uniform 150 × 150 background (3 m square; 30 692 cells) while
//                            the body drifts, heaves and turns (0.003 m, up to 0.015 m and
//                            0.01 rad a step), the donor walk seeded by the previous step
// Run with
//   build/bench/hifi/bench_overset_step --benchmark_repetitions=5 --benchmark_out=bench_overset_step.json --benchmark_out_format=json
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/grid/mesh.h"
#include "hifi/linalg/multigrid.h"
#include "hifi/overset/overset.h"
#include "hifi/grid/polygon.h"
#include "test_grids.h"  // tests/hifi: the benchmark's grids and the Dirichlet Laplacian

namespace {

using namespace panto::hifi;

constexpr int kSteps = 40;
constexpr double kStepM = 0.0043;

// The composite, its assembler and, per step of the sequence, the body's pose, assembly,
// stand-in and overset pressure matrix.
struct Scene {
  CompositeMesh reference;
  Mesh mesh;
  Polygon wall = testing::overset_benchmark_wall();
  std::unique_ptr<OversetAssembler> assembler;
  RowPattern rows;
  std::vector<int> mesh_colour;
  std::vector<Eigen::Isometry2d> pose;
  std::vector<OversetAssembly> assembly;
  std::vector<CsrMatrix> stand_in, matrix;

  Scene() {
    reference = composite_mesh({{testing::overset_benchmark_background()}, {testing::overset_benchmark_body()}});
    mesh = reference.mesh;
    assembler = std::make_unique<OversetAssembler>(mesh, reference.block_component,
                                                   std::vector<OversetComponent>{{"background", 0}, {"body", 1}});
    rows = RowPattern::of(mesh);
    const Colouring g = greedy_colouring(rows.matrix());
    mesh_colour.resize(std::size_t(mesh.n_cells));
    for (int c = 0; c < g.groups(); ++c)
      for (int q = g.group_start[std::size_t(c)]; q < g.group_start[std::size_t(c) + 1]; ++q)
        mesh_colour[std::size_t(g.rows[std::size_t(q)])] = c;
    OversetCoarseOperator S;
    for (int s = 0; s < kSteps; ++s) {
      Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
      X.translation() = Eigen::Vector2d(0, kStepM * s);
      pose.push_back(X);
      move_component(reference.mesh, reference.block_component, 1, X, mesh);
      assembly.push_back(assembler->assemble(mesh, walls(s), s > 0 ? &assembly.back() : nullptr));
      S.build(mesh, assembly.back());
      S.fill_geometric(mesh, kOversetLinkFactor);
      stand_in.push_back(S.matrix());
      const FaceMatrix F = testing::dirichlet_laplacian(mesh);
      CsrMatrix M = rows.matrix(), A;
      M.diag = F.diag;
      rows.gather(F.off, F.off, M);
      with_overset_rows(M, assembly.back(), A);
      matrix.push_back(std::move(A));
    }
  }
  std::vector<std::vector<Polygon>> walls(int s) const { return {{}, {transformed(wall, pose[std::size_t(s)])}}; }
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_Reassembly(benchmark::State& state) {
  Scene& sc = scene();
  Mesh mesh = sc.reference.mesh;
  int s = 0;
  OversetAssembly previous = sc.assembly[0];
  for (auto _ : state) {
    s = (s + 1) % kSteps;
    move_component(sc.reference.mesh, sc.reference.block_component, 1, sc.pose[std::size_t(s)], mesh);
    OversetAssembly a = sc.assembler->assemble(mesh, sc.walls(s), &previous);
    benchmark::DoNotOptimize(a.type.data());
    previous = std::move(a);
  }
}
BENCHMARK(BM_Reassembly)->Unit(benchmark::kMillisecond);

void BM_StandInBuild(benchmark::State& state) {
  Scene& sc = scene();
  Mesh mesh = sc.reference.mesh;
  OversetCoarseOperator S;
  int s = 0;
  for (auto _ : state) {
    s = (s + 1) % kSteps;
    state.PauseTiming();
    move_component(sc.reference.mesh, sc.reference.block_component, 1, sc.pose[std::size_t(s)], mesh);
    state.ResumeTiming();
    S.build(mesh, sc.assembly[std::size_t(s)]);
    S.fill_geometric(mesh, kOversetLinkFactor);
    benchmark::DoNotOptimize(S.matrix().val.data());
  }
}
BENCHMARK(BM_StandInBuild)->Unit(benchmark::kMillisecond);

void BM_Colouring(benchmark::State& state) {
  Scene& sc = scene();
  int s = 0, groups = 0;
  for (auto _ : state) {
    s = (s + 1) % kSteps;
    const Colouring g = state.range(0) == 0
                            ? overset_colouring(sc.matrix[std::size_t(s)], sc.assembly[std::size_t(s)], sc.rows, sc.mesh_colour)
                            : greedy_colouring_nonsymmetric(sc.matrix[std::size_t(s)]);
    groups = g.groups();
  }
  state.counters["groups"] = groups;
}
BENCHMARK(BM_Colouring)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_HierarchySetup(benchmark::State& state) {
  Scene& sc = scene();
  MultigridSettings ms;
  AggregationMultigrid mg(ms);
  mg.setup(sc.stand_in[0]);
  int s = 0;
  for (auto _ : state) {
    s = (s + 1) % kSteps;
    if (state.range(0) == 0)
      mg.setup(sc.stand_in[std::size_t(s)]);
    else
      mg.setup_keeping_aggregates(sc.stand_in[std::size_t(s)]);
  }
  state.counters["levels"] = mg.levels();
}
BENCHMARK(BM_HierarchySetup)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The composite of tests/hifi/overset_test.cpp's moving-body checks at 30 000 cells: a
// Cartesian background and a circle's O-grid, the body at pose(x, y, θ) of step s of
// x = 0.003 s, y = 0.05 sin(0.3 s), θ = 0.01 s. Iterations run s = 1…20 and back, so every
// step is a small move and the walks those of a moving body.
struct TurningBodyScene {
  static constexpr int kPoses = 20;
  CompositeMesh reference;
  Mesh mesh;
  Polygon wall_G;
  std::unique_ptr<OversetAssembler> assembler;
  std::vector<Eigen::Isometry2d> pose;

  TurningBodyScene() {
    const auto background = testing::uniform_block(-1.5, 1.5, -1.5, 1.5, 150, 150,
                                                   {"farfield", "farfield", "farfield", "farfield"}, "background");
    const auto body = testing::polar_block(Eigen::Vector2d::Zero(), 0.25, 0.75, 256, 32);
    reference = composite_mesh({{background}, {body}});
    mesh = reference.mesh;
    wall_G = testing::wall_polygon(body);
    assembler = std::make_unique<OversetAssembler>(mesh, reference.block_component,
                                                   std::vector<OversetComponent>{{"background", 0}, {"body", 1}});
    for (int s = 0; s <= kPoses; ++s) pose.push_back(testing::pose(0.003 * s, 0.05 * std::sin(0.3 * s), 0.01 * s));
  }
  std::vector<std::vector<Polygon>> walls(int s) const { return {{}, {transformed(wall_G, pose[std::size_t(s)])}}; }
};

void BM_ReassemblyTurningBody(benchmark::State& state) {
  static TurningBodyScene sc;
  Mesh mesh = sc.reference.mesh;
  move_component(sc.reference.mesh, sc.reference.block_component, 1, sc.pose[0], mesh);
  OversetAssembly previous = sc.assembler->assemble(mesh, sc.walls(0));
  int s = 0, direction = 1;
  long orphans = 0;
  for (auto _ : state) {
    if (s + direction < 0 || s + direction > TurningBodyScene::kPoses) direction = -direction;
    s += direction;
    move_component(sc.reference.mesh, sc.reference.block_component, 1, sc.pose[std::size_t(s)], mesh);
    OversetAssembly a = sc.assembler->assemble(mesh, sc.walls(s), &previous);
    orphans += long(a.orphans.size());
    benchmark::DoNotOptimize(a.type.data());
    previous = std::move(a);
  }
  state.counters["cells"] = mesh.n_cells;
  state.counters["fringe"] = previous.stats.n_fringe;
  state.counters["walks"] = previous.stats.n_walks;
  state.counters["orphans"] = double(orphans);
}
BENCHMARK(BM_ReassemblyTurningBody)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
