// Speed of the flow step on one core: the Re-100 cylinder on one body-fitted O-grid (fixed)
// against the same cylinder on a body O-grid over a Cartesian background, with the body
// heaving (prescribed) and coupled to a spring (explicit from rest and moving, and with
// sub-iterations); all about
// 33 000 cells, 100 steps from the impulsive start. Each benchmark runs the study's case
// through `panto run` (app::run_hifi) into a scratch directory and reports, per cell and
// step, the time loop's wall time (`timing.us_per_cell_step` of summary.json) and the whole
// run's CPU time (set-up included), with the pressure iterations per step. Run with
//   build/bench/hifi/bench_hifi --benchmark_repetitions=3 --benchmark_out=bench_hifi.json --benchmark_out_format=json
// The target: a coupled overset step ≤ 1.5 × single_grid_fixed (docs/PERFORMANCE.md).
// The BM_*OverSingleGrid benchmarks check it directly: each repetition runs the single grid
// and the overset case back to back (in alternating order) and reports the overset run's time
// over the single grid's as `ratio`; the machine's speed drifts by 10–30 % between the
// benchmarks of one run, and cancels in this ratio. Their median over repetitions:
//   build/bench/hifi/bench_hifi --benchmark_filter=OverSingleGrid --benchmark_repetitions=8
#include <sys/resource.h>

#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "app/run_hifi.h"
#include "core/config.h"
#include "core/log.h"

namespace {

namespace fs = std::filesystem;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

struct RunTimes {
  double us_loop = 0, us_cpu = 0, iterations = 0, cells = 0, setups = 0;
};

// One run of a study's case with overrides in a scratch directory.
RunTimes run_once(const std::string& study, const std::vector<std::string>& overrides, const fs::path& dir) {
  panto::Config config = panto::Config::from_file(fs::path(PANTO_SOURCE_DIR) / "studies" / study / "case.toml");
  for (const auto& o : overrides) config.apply_override(o);
  fs::remove_all(dir);
  fs::create_directories(dir);
  panto::Log log;
  log.set_quiet(true);
  const double c0 = cpu_seconds();
  const panto::Json j = panto::app::run_hifi(config, dir, true, panto::Json::object(), log);
  const double cpu = cpu_seconds() - c0;
  const auto& t = j["timing"];
  RunTimes r;
  r.cells = t["cells"].get<double>();
  r.us_loop = t["us_per_cell_step"].get<double>();
  r.us_cpu = 1e6 * cpu / (r.cells * t["steps"].get<double>());
  r.iterations = t["pressure_iterations_per_step"].get<double>();
  if (j.contains("overset"))
    r.setups = j["overset"]["pressure_hierarchy_setups"].get<double>() / j["overset"]["assemblies"].get<double>();
  fs::remove_all(dir);
  return r;
}

void run_case(benchmark::State& state, const std::string& study, const std::vector<std::string>& overrides) {
  const fs::path dir = fs::temp_directory_path() / ("panto_bench_hifi_" + std::to_string(state.range(0)));
  RunTimes r;
  for (auto _ : state) r = run_once(study, overrides, dir);
  state.counters["us_per_cell_step"] = r.us_loop;
  state.counters["cpu_us_per_cell_step"] = r.us_cpu;
  state.counters["pressure_iterations"] = r.iterations;
  state.counters["cells"] = r.cells;
  state.counters["hierarchy_setups_per_assembly"] = r.setups;
}

const std::vector<std::string> kShort = {"solver.end_time_s=2", "solver.spin_up_s=1", "solver.threads=1",
                                         "output.fields_every=0", "output.checkpoint_every=0"};

std::vector<std::string> with(std::vector<std::string> extra) {
  std::vector<std::string> all = kShort;
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

// One O-grid of 256 × 129 = 33 024 cells, the body fixed.
const std::vector<std::string> kSingleGrid = {"grid.cells_around=256", "grid.cells_radial=129"};
void BM_SingleGridFixed(benchmark::State& state) { run_case(state, "cylinder_re100", with(kSingleGrid)); }

// The single grid and an overset case back to back, in alternating order; `ratio` is the
// overset run's loop time per cell-step over the single grid's.
void run_pair(benchmark::State& state, const std::vector<std::string>& overset_overrides) {
  const fs::path dir = fs::temp_directory_path() / ("panto_bench_hifi_pair_" + std::to_string(state.range(0)));
  static int repetition = 0;
  RunTimes single, overset;
  for (auto _ : state) {
    if (repetition++ % 2 == 0) {
      single = run_once("cylinder_re100", with(kSingleGrid), dir);
      overset = run_once("cylinder_re100_overset", overset_overrides, dir);
    } else {
      overset = run_once("cylinder_re100_overset", overset_overrides, dir);
      single = run_once("cylinder_re100", with(kSingleGrid), dir);
    }
  }
  state.counters["ratio"] = overset.us_loop / single.us_loop;
  state.counters["cpu_ratio"] = overset.us_cpu / single.us_cpu;
  state.counters["us_per_cell_step"] = overset.us_loop;
  state.counters["single_grid_us_per_cell_step"] = single.us_loop;
  state.counters["pressure_iterations"] = overset.iterations;
}
// Body O-grid 128 × 40 over a 200 × 140 background (33 120 cells), heaving A = 0.2 D at 0.17 Hz.
void BM_OversetHeaving(benchmark::State& state) {
  run_case(state, "cylinder_re100_overset",
           with({"motion.type=\"harmonic\"", "motion.amplitude_m=[0.0, 0.2]", "motion.frequency_Hz=0.17"}));
}
// The same grids with the body on a transverse spring (mass ratio 10, f_n = 0.17 Hz, 2 %
// damping), the structure and flow exchanging forces and poses every step.
const std::vector<std::string> kSpring = {
    "motion.type=\"spring\"", "structure.name=\"body\"", "structure.dofs=[\"y\"]",
    "structure.mass_kg_per_m=7.854", "structure.stiffness_N_per_m2=[8.961, 8.961]",
    "structure.damping_Ns_per_m2=[0.3357, 0.3357]"};
void BM_OversetCoupledExplicit(benchmark::State& state) {
  std::vector<std::string> o = with(kSpring);
  o.push_back("coupling.max_iterations=1");
  run_case(state, "cylinder_re100_overset", o);
}
// The explicit coupling with the body started at 0.21 m/s (= 2π f A of the heaving case): it
// moves about as far per step as the heaving body, and its pressure hierarchy is set up about
// as often (the body started from rest barely moves in 100 steps and keeps it throughout).
void BM_OversetCoupledExplicitMoving(benchmark::State& state) {
  std::vector<std::string> o = with(kSpring);
  o.insert(o.end(), {"coupling.max_iterations=1", "structure.initial_velocity_mps=[0.0, 0.2136]"});
  run_case(state, "cylinder_re100_overset", o);
}
void BM_OversetCoupledSubIterations(benchmark::State& state) {
  std::vector<std::string> o = with(kSpring);
  o.insert(o.end(), {"coupling.max_iterations=6", "coupling.relative_tolerance=1e-4", "coupling.tolerance_m=1e-7"});
  run_case(state, "cylinder_re100_overset", o);
}

void BM_CoupledExplicitOverSingleGrid(benchmark::State& state) {
  std::vector<std::string> o = with(kSpring);
  o.push_back("coupling.max_iterations=1");
  run_pair(state, o);
}
void BM_CoupledExplicitMovingOverSingleGrid(benchmark::State& state) {
  std::vector<std::string> o = with(kSpring);
  o.insert(o.end(), {"coupling.max_iterations=1", "structure.initial_velocity_mps=[0.0, 0.2136]"});
  run_pair(state, o);
}

}  // namespace

BENCHMARK(BM_CoupledExplicitOverSingleGrid)->Arg(5)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_CoupledExplicitMovingOverSingleGrid)->Arg(6)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_SingleGridFixed)->Arg(0)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_OversetHeaving)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_OversetCoupledExplicit)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_OversetCoupledExplicitMoving)->Arg(4)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_OversetCoupledSubIterations)->Arg(3)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
