// Pod::compute on the composite sampled fields of a pan-head training run: u and v stacked on
// the studies' 62 × 47 raster (5828 rows, 5 mm spacing), 300 frames (0.12 s at 2.5 kHz), a disc of
// points excluded (the bodies' sweep). The frames are a synthetic wake: a travelling vortex
// street (two shedding harmonics) on a mean flow plus 1 % seeded noise, so the spectrum has a
// few leading pairs and a full tail, as a real run's.
//   BM_PodOfSampledFrames/300/-1   every mode of non-zero energy (what fit/pod_training.h computes)
//   BM_PodOfSampledFrames/300/20   the same, keeping 20
// Run with
//   build/bench/rom/bench_pod --benchmark_repetitions=5
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "rom/pod.h"

namespace {

constexpr int kNx = 62, kNy = 47;
constexpr double kDx = 0.005;

struct Frames {
  Eigen::MatrixXd X;
  Eigen::VectorXd area;
  std::vector<bool> excluded;
  explicit Frames(int m) {
    const int n = kNx * kNy;
    X.resize(2 * n, m);
    area = Eigen::VectorXd::Constant(2 * n, kDx * kDx);
    excluded.assign(std::size_t(2 * n), false);
    std::mt19937_64 engine(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double pi = std::numbers::pi, f = 1000.0, Ts = 4e-4, c = 0.8 * 125.0;  // 1 kHz shedding, 450 km/h
    for (int s = 0; s < m; ++s)
      for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) {
          const int p = i + kNx * j;
          const double x = (i + 0.5) * kDx, y = (j + 0.5) * kDx - 0.12, t = s * Ts;
          if (std::hypot(x - 0.08, y) < 0.025) {
            excluded[std::size_t(p)] = excluded[std::size_t(n + p)] = true;
            X(p, s) = X(n + p, s) = 0;
            continue;
          }
          const double phase = 2 * pi * f * (t - x / c), envelope = std::exp(-y * y / 2e-4) * (x > 0.08 ? 1.0 : 0.2);
          X(p, s) = 125 + 20 * envelope * (std::cos(phase) + 0.3 * std::cos(2 * phase)) + 1.25 * normal(engine);
          X(n + p, s) = 30 * envelope * std::sin(phase) * y / 0.014 + 1.25 * normal(engine);
        }
  }
};

void BM_PodOfSampledFrames(benchmark::State& state) {
  const Frames f(int(state.range(0)));
  for (auto _ : state) {
    const panto::rom::Pod pod = panto::rom::Pod::compute(f.X, f.area, f.excluded, int(state.range(1)));
    benchmark::DoNotOptimize(pod.energies().data());
  }
  state.counters["rows"] = double(f.X.rows());
}
BENCHMARK(BM_PodOfSampledFrames)->Args({300, -1})->Args({300, 20})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
