// Speed of the aerodynamic surrogate, on one core:
//  - BM_Pcs450_10s_SurrogateFullRun: the whole `pcs::run_pcs` of a 10 s run at 450 km/h
//    (Δt = 1e-4 s) loaded by a surrogate of the shipped model's size, histories, filtering,
//    statistics and spectra included (target ≥ 1000× real time: ≤ 10 ms);
//  - BM_Pcs450_10s_SurrogateEvaluate: the same run as one design evaluation (pcs::PcsEvaluator:
//    contact statistics only, nothing kept or written; target ≤ 50 ms);
//  - BM_SurrogateCoupledStep: one coupling step of the same case (Newmark step, contact,
//    catenary, surrogate forces and commit), against the hifi-coupled run of the pan-head
//    section (target: the surrogate-coupled run ≥ 1e4× faster per simulated second);
//  - BM_Pod300Frames: rom::Pod::compute on 300 frames of the pan-head section's sampled
//    field (62 × 47 points, u and v stacked; target ≤ 2 s).
// Run with
//   build/bench/rom/bench_rom --benchmark_repetitions=3 --benchmark_out=bench_rom.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "pcs/pcs_case.h"
#include "bench/pcs_450_case.h"
#include "pcs/simulation.h"
#include "rom/pod.h"
#include "rom/reflection.h"
#include "rom/surrogate_aero.h"
#include "rom/surrogate_model.h"

namespace {

using panto::rom::SurrogateInputBinding;

// The hifi-coupled pan-head section at 450 km/h: 2.95 µs per cell-step on 31 064 cells, one
// step per 8 µs simulated (studies/panhead_450_coupled/README.md).
constexpr double kHifiCoupledWall_s_per_simulated_s = 2.95e-6 * 31064 / 8e-6;

using panto::bench::case_450;

// A surrogate of the shipped model's size, made up (plausible, not fitted): inputs the pan-head
// heave and the strip–pan-head gap, outputs the strip's and the support's lift per span, ARX
// orders na = 2, nb = 3 per input, an AR(30) residual, Ts = 1e-4 s (one model step per pcs step).
panto::rom::SurrogateModel surrogate_450() {
  using namespace panto::rom;
  SurrogateModel m;
  m.description = "bench: pan-head section, two bodies, 450 km/h";
  m.sample_time_s = 1e-4;
  m.inputs = {{"head_heave_m", "m", 0.0, 0.01}, {"gap_m", "m", 0.0, 0.001}};
  // Reflection coefficients of alternating sign and falling magnitude: a stationary AR(30).
  Eigen::VectorXd kappa(30), alpha(30);
  for (int i = 0; i < 30; ++i) kappa(i) = (i % 2 == 0 ? 0.8 : -0.5) * std::pow(0.93, i);
  polynomial_from_reflection(kappa.data(), 30, alpha.data());
  const ArNoise residual(-alpha, 0.05);
  auto output = [&](const char* name, double mean, double scale, double b_gain) {
    OutputModel o;
    o.name = name;
    o.mean = mean;
    o.scale = scale;
    const Eigen::Vector3d b(0.02 * b_gain, 0.01 * b_gain, 0.005 * b_gain);
    o.model = ArxModel(ArxOrders{2, {3, 3}, {0, 0}}, Eigen::Vector2d(1.6, -0.7), {b, -0.5 * b});
    o.noise = residual;
    return o;
  };
  m.outputs = {output("strip_lift", 40, 5, 1.0), output("support_lift", 25, 3, -0.6)};
  return m;
}

panto::rom::SurrogateAeroSettings binding_450() {
  // Table 1 masses: lower arm 0, upper frame 1, pan head 2, contact strip 3.
  panto::rom::SurrogateAeroSettings s;
  s.inputs = {{SurrogateInputBinding::Quantity::kDisplacement, 2, -1},
              {SurrogateInputBinding::Quantity::kDisplacement, 3, 2}};
  s.outputs = {{3, 1.2}, {2, 1.94}};
  s.noise = true;
  s.seed = 7;
  return s;
}

// state.range(0) = 0: the same without the AR residual, to show what its noise costs.
void BM_Pcs450_10s_SurrogateFullRun(benchmark::State& state) {
  const auto pc = case_450();
  const auto model = surrogate_450();
  auto settings = binding_450();
  settings.noise = state.range(0) != 0;
  for (auto _ : state) {
    panto::rom::SurrogateAero aero(model, settings, pc.pantograph.dof());
    auto r = panto::pcs::run_pcs(pc, aero);
    benchmark::DoNotOptimize(r.raw.std_N);
  }
  state.counters["simulated_s"] = pc.duration_s();
  state.counters["real_time_factor"] = benchmark::Counter(
      pc.duration_s() * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["speedup_vs_hifi"] = benchmark::Counter(
      kHifiCoupledWall_s_per_simulated_s * pc.duration_s() * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Pcs450_10s_SurrogateFullRun)->ArgName("noise")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// One design evaluation of the same case (issue 22): `pcs::PcsEvaluator::evaluate`, the whole
// run for its contact statistics only (raw and 20 Hz force: mean, σ, F_max, F_min, loss of
// contact; contact-point amplitude; EN 50367 checks), one evaluator kept as an optimiser keeps
// it (target ≤ 50 ms).
void BM_Pcs450_10s_SurrogateEvaluate(benchmark::State& state) {
  const auto pc = case_450();
  const auto model = surrogate_450();
  auto settings = binding_450();
  settings.noise = state.range(0) != 0;
  panto::pcs::PcsEvaluator evaluator;
  for (auto _ : state) {
    panto::rom::SurrogateAero aero(model, settings, pc.pantograph.dof());
    auto e = evaluator.evaluate(pc, aero);
    benchmark::DoNotOptimize(e.filtered.std_N);
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      pc.duration_s() * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Pcs450_10s_SurrogateEvaluate)->ArgName("noise")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// 1 s of coupling steps (10 000), without the post-processing.
void BM_SurrogateCoupledStep(benchmark::State& state) {
  const auto pc = case_450();
  const auto model = surrogate_450();
  const auto settings = binding_450();
  const long steps = 10000;
  for (auto _ : state) {
    state.PauseTiming();
    panto::rom::SurrogateAero aero(model, settings, pc.pantograph.dof());
    panto::pcs::PcsSimulator sim(pc, aero);
    sim.initialise();
    state.ResumeTiming();
    double acc = 0;
    for (long i = 0; i < steps; ++i) {
      sim.advance();
      acc += sim.contact_force_N();
    }
    benchmark::DoNotOptimize(acc);
  }
  const double simulated_s = double(steps) * 1e-4;
  state.counters["time_per_step"] = benchmark::Counter(double(state.iterations() * steps),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s * double(state.iterations()),
                                                          benchmark::Counter::kIsRate);
  // hifi wall per simulated second over ours: (s/s) × (simulated s per wall s)
  state.counters["speedup_vs_hifi"] = benchmark::Counter(
      kHifiCoupledWall_s_per_simulated_s * simulated_s * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SurrogateCoupledStep)->Unit(benchmark::kMillisecond);

// 300 frames of a u, v field on 62 × 47 points (5828 rows): a few travelling waves of
// distinct wavelengths and frequencies plus a small deterministic ripple, so that the
// spectrum of singular values is full (no exact low rank for the SVD to exploit).
void BM_Pod300Frames(benchmark::State& state) {
  constexpr int nx = 62, ny = 47, points = nx * ny, frames = 300;
  constexpr double pi = std::numbers::pi;
  Eigen::MatrixXd snapshots(2 * points, frames);
  for (int t = 0; t < frames; ++t)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = double(i) / (nx - 1), y = double(j) / (ny - 1), phase = 2 * pi * t / 25.0;
        double u = 1.0, v = 0.0;
        for (int m = 1; m <= 6; ++m) {
          u += std::sin(pi * m * x - m * phase) * std::sin(pi * y) / m;
          v += std::cos(pi * m * x - m * phase) * std::sin(2 * pi * y) / m;
        }
        const double ripple = 1e-3 * std::sin(12.9898 * (i + 1) + 78.233 * (j + 1) + 3.1 * t);
        snapshots(j * nx + i, t) = u + ripple;
        snapshots(points + j * nx + i, t) = v - ripple;
      }
  const Eigen::VectorXd area_m2 = Eigen::VectorXd::Constant(2 * points, 1e-6);
  for (auto _ : state) {
    auto pod = panto::rom::Pod::compute(snapshots, area_m2);
    benchmark::DoNotOptimize(pod.energies().data());
  }
  state.counters["rows"] = 2 * points;
  state.counters["frames"] = frames;
}
BENCHMARK(BM_Pod300Frames)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
