// The composite sampled field of a moving pan-head section: FieldSampler::update (point
// location, ownership and stencils) and sample_flow (ω and Q per cell, then u, v, p, ω, Q
// and the owner on the raster), per call, the grids moved a step between calls.
//
// Grids: studies/panhead_450_cfd_only refined 1.5× in each direction (background 270 × 165,
// strip 192 × 72, support 192 × 60: 69 894 cells); raster 400 × 200 over x −0.1 .. 0.5 m,
// y −0.2 .. 0.1 m (1.5 mm: the bodies and the near wake). Between calls both bodies move
// 0.1 mm and the strip turns 0.001 rad: a few steps of a pantograph's motion.
//   BM_SampleMovingPanHead/0   a new sampler per call (cold: every point located afresh)
//   BM_SampleMovingPanHead/1   one sampler for the sequence (warm start from the last call)
//   BM_AssemblyMovingPanHead   the overset assembly of the same moves, for scale
// Run with
//   build/bench/hifi/bench_sampled_field --benchmark_repetitions=5
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "hifi/overset/overset.h"
#include "hifi/run/sampled_field.h"
#include "test_grids.h"  // tests/hifi: the study's composite

namespace {

using namespace panto::hifi;

constexpr int kCalls = 40;

struct Scene {
  testing::CaseComposite cc = testing::overset_case_composite(
      std::string(PANTO_SOURCE_DIR) + "/studies/panhead_450_cfd_only/case.toml",
      {"grid.block[0].cells=[270, 165]", "grid.component[0].cells_around=192", "grid.component[0].cells_radial=72",
       "grid.component[1].cells_around=192", "grid.component[1].cells_radial=60"});
  Mesh mesh = cc.reference;
  std::unique_ptr<OversetAssembler> assembler;
  std::vector<std::vector<Eigen::Isometry2d>> pose;
  std::vector<OversetAssembly> assembly;
  std::vector<double> u, v, p;
  std::vector<Eigen::Matrix2d> G;
  const RasterSpec raster{-0.1, 0.5, -0.2, 0.1, 400, 200};

  Scene() {
    assembler = std::make_unique<OversetAssembler>(mesh, cc.block_component, cc.components);
    for (int s = 0; s < kCalls; ++s) {
      std::vector<Eigen::Isometry2d> X(3, Eigen::Isometry2d::Identity());
      X[1].translate(Eigen::Vector2d(0, 1e-4 * s));
      X[1].rotate(1e-3 * s);
      X[2].translate(Eigen::Vector2d(0, -1e-4 * s));
      pose.push_back(X);
      move(s);
      assembly.push_back(assembler->assemble(mesh, walls(s), s > 0 ? &assembly.back() : nullptr));
    }
    const auto n = std::size_t(mesh.n_cells);
    u.resize(n);
    v.resize(n);
    p.resize(n);
    G.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const Eigen::Vector2d x = mesh.C[c];
      u[c] = 125 + 10 * std::sin(40 * x.y());
      v[c] = 5 * std::cos(30 * x.x());
      p[c] = 100 * x.x() * x.y();
      G[c] << 0, 400 * std::cos(40 * x.y()), -150 * std::sin(30 * x.x()), 0;
    }
  }
  void move(int s) {
    for (int k = 1; k < 3; ++k) move_component(cc.reference, cc.block_component, k, pose[std::size_t(s)][std::size_t(k)], mesh);
  }
  std::vector<std::vector<Polygon>> walls(int s) const {
    return {{}, {transformed(cc.walls_G[1], pose[std::size_t(s)][1])}, {transformed(cc.walls_G[2], pose[std::size_t(s)][2])}};
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_SampleMovingPanHead(benchmark::State& state) {
  Scene& sc = scene();
  const bool warm = state.range(0) == 1;
  auto sampler = std::make_unique<FieldSampler>(sc.raster, *sc.assembler);
  int s = 0;
  SamplerStats st;
  for (auto _ : state) {
    state.PauseTiming();
    sc.move(s);
    if (!warm) sampler = std::make_unique<FieldSampler>(sc.raster, *sc.assembler);
    state.ResumeTiming();
    sampler->update(sc.mesh, sc.assembly[std::size_t(s)], sc.walls(s));
    const SampledFrame f = sample_flow(*sampler, 0.0, s, sc.u, sc.v, sc.p, sc.G);
    benchmark::DoNotOptimize(f.fields.data());
    st = sampler->stats();
    s = (s + 1) % kCalls;
  }
  state.counters["cells"] = sc.mesh.n_cells;
  state.counters["points"] = sc.raster.size();
  state.counters["flow_points"] = st.n_flow;
  state.counters["walks"] = st.n_walks;
  state.counters["bucket_searches"] = st.n_bucket_searches;
  state.counters["max_walk_steps"] = st.max_walk_steps;
}
BENCHMARK(BM_SampleMovingPanHead)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_AssemblyMovingPanHead(benchmark::State& state) {
  Scene& sc = scene();
  int s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sc.move(s);
    state.ResumeTiming();
    const OversetAssembly a = sc.assembler->assemble(sc.mesh, sc.walls(s), &sc.assembly[std::size_t((s + kCalls - 1) % kCalls)]);
    benchmark::DoNotOptimize(a.type.data());
    s = (s + 1) % kCalls;
  }
}
BENCHMARK(BM_AssemblyMovingPanHead)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
