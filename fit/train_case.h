// A training file (`panto rom train TRAIN.toml --out MODEL`): which forced-motion hifi runs
// train the surrogate, which of their columns are its inputs and outputs, the sample time and
// the model orders to try. Its keys are their own table (train_key_table()), listed by
// `panto rom train --help`; unknown keys are errors, as in case files.
//
//   [train]   name, form = "physical" | "dimensionless", sample_time_s (physical) or
//             reduced_sample_time (dimensionless: Ts U/D), runs = ["RUN", ...] (hifi run
//             directories, relative to the file), validation_runs (held back: checked, never
//             fitted), start_s (samples from here: the transient before is dropped), period_s
//             (a periodic excitation: the deterministic part is fitted to the periodic part)
//   [[input]] name, unit, column (of timeseries/motion.csv), minus (a column subtracted: a gap)
//   [[output]] name, unit, column (of motion.csv or forces.csv)
//   [model]   na, nb (grids of orders), delays (one per input), criterion = "aic" |
//             "validation", loss = "huber" | "cauchy" | "l2", max_pole_radius, noise_order, band_Hz (the
//             periodic part's band), check_bands_Hz (edges of the PSD bands checked)
//   [pod]     optional POD-ARX (fit/pod_training.h), physical form only: runs and
//             validation_runs with sampled fields, window_s and validation_window_s ([start,
//             end]: a later part of a training run can be held back), fields, name, unit,
//             every, modes or energy_fraction, na, nb, output_error, noise_order
//
// Dimensionless form: each run's speed U, density ρ and reference length D come from its
// case.resolved.toml ([flow]); its displacements are taken over D, velocities over U, forces
// per span over q D, and it is sampled at Ts = reduced_sample_time D/U, so runs at several
// speeds train one model (rom::SurrogateForm). Periodic excitation (period_s > 0, fit/
// periodic.h): the output-error fit sees each run's periodic part below band_Hz, where the
// response to the motion stands above the shedding; the noise model is fitted to what the
// deterministic part leaves of the whole record.
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/case_keys.h"
#include "core/json.h"
#include "fit/free_run.h"
#include "fit/pod_training.h"
#include "fit/training_set.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

struct TrainColumn {
  std::string name, unit;
  std::string column;  ///< the run's time-series column
  std::string minus;   ///< "" or a column subtracted from it
};

/// The [pod] section: what POD-ARX trains on (the settings' runs are filled from these when the
/// model's inputs exist).
struct PodSpec {
  std::vector<std::filesystem::path> runs, validation_runs;
  double start_s = std::numeric_limits<double>::quiet_NaN(), end_s = std::numeric_limits<double>::infinity();
  double validation_start_s = std::numeric_limits<double>::quiet_NaN(),
         validation_end_s = std::numeric_limits<double>::infinity();
  PodTrainSettings settings;
};

struct TrainSpec {
  std::string name = "surrogate";
  bool dimensionless = false;
  double sample_time_s = 1e-4;       ///< physical form
  double reduced_sample_time = 0;    ///< dimensionless form: Ts U / D
  double period_s = 0;               ///< > 0: a periodic excitation of this period
  double band_Hz = 250;              ///< the periodic part's band
  std::vector<double> check_bands_Hz;  ///< PSD band edges checked (empty: none)
  std::vector<std::filesystem::path> runs, validation_runs;
  double start_s = 0;
  /// Each run's own start (runs, then validation_runs), overriding start_s; empty: start_s.
  std::vector<double> run_starts_s;
  /// The start of run directory `dir` (one of runs or validation_runs), else start_s.
  double start_of(const std::filesystem::path& dir) const;
  std::vector<TrainColumn> inputs, outputs;
  std::vector<int> na{1, 2, 3, 4}, nb{1, 2, 3};
  std::vector<int> delays;          ///< one per input
  bool validation_criterion = false;  ///< orders by the validation fit (else AIC)
  std::string loss = "huber";
  double max_pole_radius = 1;       ///< of the deterministic part's poles
  int noise_order = 20;
  std::optional<PodSpec> pod;  ///< [pod]: POD-ARX after the force model

  /// Reads and checks a training file; with `check_runs`, every run directory must hold the
  /// columns named (without: its keys alone, e.g. before the runs exist).
  static TrainSpec from_file(const std::filesystem::path& file, bool check_runs = true);
};

/// The keys of training files.
const KeyTable& train_key_table();

/// The flow scales of a hifi run, from its case.resolved.toml [flow].
struct FlowScales {
  double speed_mps = 0, density_kg_per_m3 = 0, reference_length_m = 0;
  double dynamic_pressure_times_length() const { return 0.5 * density_kg_per_m3 * speed_mps * speed_mps * reference_length_m; }
};

/// One hifi run directory as a training run, in physical units, at the run's sample time (the
/// spec's, or its reduced sample time at the run's speed): the columns of its
/// timeseries/motion.csv and forces.csv (joined on time) from start_s, resampled
/// (training_set.h). InputError naming the file for a missing column or an uneven time step.
struct HifiRun {
  TrainingRun physical;
  double sample_time_s = 0;
  FlowScales flow;
  bool held = false;  ///< a held section (no motion.csv): its inputs are 0
};
HifiRun load_hifi_run(const std::filesystem::path& run_dir, const TrainSpec& spec);

/// A run in the model's units: as it is (physical form) or over the flow's scales.
TrainingRun model_units(const HifiRun& run, const TrainSpec& spec);

/// A hifi run's timeseries/motion.csv and forces.csv (their whole rows, the fewer of the two)
/// low-passed (zero phase, at `cutoff_fraction` of the new Nyquist frequency) and kept every
/// `every`-th row into `out_dir`, with its case.resolved.toml: a small run directory that
/// training files read as they read the run. Returns the rows written.
std::size_t thin_run(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir, int every,
                     double cutoff_fraction = 0.8);

/// The composite sampled frames of a hifi run (RUN/sampled/*.vti) whose time lies in [from_s,
/// to_s], copied into out_dir/sampled/ with their own sampled.pvd: the frame set a study ships
/// for its POD. Returns the frames copied; InputError for a run without frames or a window
/// holding none.
std::size_t copy_sampled_frames(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir, double from_s,
                                double to_s);

struct TrainReport {
  rom::SurrogateModel model;
  Json summary;  ///< per output: the chosen orders, fit %, σ ratio, solver summary; timings
  /// The model's free run on the validation runs (none: the training runs), for MODEL/fit/.
  std::vector<FreeRun> free_runs;
};

/// Fits every output (orders by the spec's criterion, least squares then the Ceres output-error
/// refinement, the AR residual) and assembles the model. `progress(line)` gets one line per
/// stage.
TrainReport train_surrogate(const TrainSpec& spec, const std::function<void(const std::string&)>& progress = {});

}  // namespace panto::fit
