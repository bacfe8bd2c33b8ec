// Speed of the pantograph–catenary model: a 10 s run at 450 km/h with Δt = 1e-4 s on one
// core (target: ≥ 2000× faster than real time, i.e. ≤ 5 ms wall). Run with
//   build/bench/bench_pcs --benchmark_out=bench_pcs.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include "core/config.h"
#include "pcs/pcs_case.h"
#include "bench/pcs_450_case.h"
#include "pcs/simulation.h"

namespace {

using panto::bench::case_450;

// The time loop alone: Newmark steps with the contact law, histories recorded.
void BM_Pcs450_10s_Dynamics(benchmark::State& state) {
  const auto pc = case_450();
  panto::pcs::NoAero aero;
  for (auto _ : state) {
    panto::pcs::PcsSimulator sim(pc, aero);
    sim.initialise();
    const long n = long(pc.duration_s() / sim.coupling_step_s() + 0.5);
    double acc = 0;
    for (long i = 0; i < n; ++i) {
      sim.advance();
      acc += sim.contact_force_N();
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["simulated_s"] = pc.duration_s();
  state.counters["real_time_factor"] = benchmark::Counter(
      pc.duration_s() * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Pcs450_10s_Dynamics)->Unit(benchmark::kMillisecond);

// The whole run: dynamics, kinematics of every sample, filtering, statistics and spectra.
void BM_Pcs450_10s_FullRun(benchmark::State& state) {
  const auto pc = case_450();
  panto::pcs::NoAero aero;
  for (auto _ : state) {
    auto r = panto::pcs::run_pcs(pc, aero);
    benchmark::DoNotOptimize(r.raw.std_N);
  }
  state.counters["simulated_s"] = pc.duration_s();
  state.counters["real_time_factor"] = benchmark::Counter(
      pc.duration_s() * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Pcs450_10s_FullRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
