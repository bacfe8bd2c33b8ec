// Speed of the surrogate's identification on the shipped training set: the training file
// read and checked, its runs loaded, the orders selected, the least-squares start, the Ceres
// output-error fit and the AR residual of every output (`panto rom train` less writing the
// model; target ≤ 60 s on the 2-core machine). One Ceres thread, as `panto rom train` runs.
// What it trains is whatever the file holds when it runs. Run with
//   build/bench/fit/bench_fit --benchmark_repetitions=3 --benchmark_out=bench_fit.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include "fit/train_case.h"

namespace {

void BM_RomTrain_Shipped(benchmark::State& state) {
  const std::filesystem::path file = PANTO_SOURCE_DIR "/studies/surrogate_training/surrogate_450.toml";
  long samples = 0;
  for (auto _ : state) {
    const panto::fit::TrainSpec spec = panto::fit::TrainSpec::from_file(file);
    const panto::fit::TrainReport r = panto::fit::train_surrogate(spec);
    samples = r.model.training_runs.empty() ? 0 : r.model.training_runs.front().samples;
    benchmark::DoNotOptimize(r.model.outputs.data());
  }
  state.counters["samples"] = double(samples);
}
BENCHMARK(BM_RomTrain_Shipped)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
