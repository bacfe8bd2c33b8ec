// Speed of one pressure solve (CG with the aggregation multigrid, K-cycle, to 1e-8 from zero,
// a fixed random right-hand side) on the two-point Laplacian of three grids of the overset
// benchmark's size, with either matching of the aggregation (`solver.pressure_aggregation`):
//   0: the overset benchmark's background alone, 200 × 140 over 75 × 50 m clustered to 0.07 m
//   1: the single grid of the benchmark, the Re-100 cylinder's O-grid 256 × 129
//   2: a uniform 200 × 140 grid
// the second argument 0 = "strongest", 1 = "compact", and the third the matching
// (`solver.pressure_matching`) 0 = "greedy", 1 = "dominant". A solve takes tens of milliseconds,
// so Google Benchmark repeats it enough to time it on this noisy machine, where whole runs
// scatter by ±10 %. Run with
//   build/bench/hifi/bench_pressure --benchmark_repetitions=5 --benchmark_out=bench_pressure.json --benchmark_out_format=json
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "hifi/grid/grid_gen.h"
#include "hifi/grid/mesh.h"
#include "hifi/grid/polygon.h"
#include "hifi/linalg/pressure_solver.h"
#include "test_grids.h"  // tests/hifi: the Dirichlet Laplacian of the multigrid tests

namespace {

using namespace panto::hifi;

Mesh grid(int which) {
  if (which == 0)
    return assemble_mesh({testing::overset_benchmark_background()});
  if (which == 1) return assemble_mesh({o_grid(Polygon::circle(0.5, {0, 0}, 512), 256, 129, 0.005, 25.0).block});
  return assemble_mesh({cartesian_block(-25, 50, -25, 25, 200, 140)});
}

void BM_PressureSolve(benchmark::State& state) {
  const Mesh m = grid(int(state.range(0)));
  const FaceMatrix A = testing::dirichlet_laplacian(m);
  PressureSolverSettings s;
  s.compact_aggregates = state.range(1) == 1;
  s.dominant_matching = state.range(2) == 1;
  PressureSolver solver(m, s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> b(std::size_t(m.n_cells)), x(b.size(), 0.0);
  for (double& v : b) v = u(rng);
  solver.solve(A, b, x, 1e-8);  // the set-up, outside the timing
  int iterations = 0;
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), 0.0);
    iterations = solver.solve(A, b, x, 1e-8).iterations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["iterations"] = iterations;
  state.counters["cells"] = m.n_cells;
}
BENCHMARK(BM_PressureSolve)->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
