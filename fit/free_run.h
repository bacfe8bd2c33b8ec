// The free run of a model file's outputs on the physical runs it was validated on (or, with
// none held back, trained on), as `panto rom train` keeps it beside the model for plots and
// reports (`panto report MODEL`):
//  - per output and run, the measured output y, the model's deterministic free run ŷ (G(q) on
//    the run's inputs, its first lags taken from y: the ŷ of fit/validation.h's fit %) and the
//    residual y − ŷ, in the output's unit, from the model's first free sample on;
//  - per output, the Welch PSD of those residuals (Hann segments, 50 % overlap, each run's
//    segments averaged together), which the AR residual model's one-sided PSD
//    S(f) = 2 σ_w² Ts / |A(e^{i2πfTs})|² (rom/ar_noise.h, times scale²) should follow.
//
// Files, MODEL/fit/ (CSV with '#' metadata lines, units in the header, core/csv.h):
//   <output>_<run>.csv           time_s, measured_<u>, simulated_<u>, residual_<u> (u the output's
//                                unit, "N/m" → N_per_m); metadata kind = free_run, output, unit,
//                                run, role (validation | training), sample_time_s, samples,
//                                every (rows keep every M-th sample), fit_percent (all samples)
//   <output>_residual_psd.csv    frequency_Hz, residual_psd_<u>_squared_per_Hz; metadata kind =
//                                residual_psd, output, unit, role, runs, segment_length, segments
// A long record is thinned to every M-th sample for plotting (at most kMaxFitRowsPerFile rows,
// kMaxFitRows over all files: about 9 MB); the PSD is always of every sample.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fit/training_set.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

inline constexpr long kMaxFitRowsPerFile = 20000;
inline constexpr long kMaxFitRows = 100000;

struct FreeRun {
  std::string output, unit, run;
  bool validation = false;   ///< a run held back from the fit (else one it was fitted on)
  double sample_time_s = 0;  ///< the model's Ts
  double start_time_s = 0;   ///< the run's own time at measured(0)
  int every = 1;             ///< the samples kept: every M-th, so sample k is at start + k·M·Ts
  double fit_percent = rom::kNotComputed;  ///< 100 (1 − ‖y − ŷ‖/‖y − ȳ‖) over every sample
  Eigen::VectorXd measured, simulated;     ///< output unit
  Eigen::VectorXd residual() const { return measured - simulated; }
};

/// Every output of `model` on every run of `physical` (in physical units: the model's input
/// offsets and scales and output means and scales are applied), each from the output's first
/// free sample. Throws InputError if the set has other channel counts than the model.
std::vector<FreeRun> free_runs(const rom::SurrogateModel& model, const TrainingSet& physical, bool validation);

struct ResidualPsd {
  std::vector<double> frequency_Hz, psd;  ///< one-sided, unit²/Hz; empty: no run was long enough
  int segment_length = 0, segments = 0;
};

/// The Welch PSD of the residuals of `runs` (one output's, at every sample): segments of the
/// largest power of two ≤ min(4096, shortest run / 4) samples (at least 7 per run), at least
/// 16; runs shorter than a segment are left out.
ResidualPsd residual_psd(const std::vector<const FreeRun*>& runs);

/// Replaces MODEL/fit/ with the files above for `runs` (as free_runs gives them, every = 1).
/// Returns the files written.
std::vector<std::filesystem::path> write_fit_records(const std::filesystem::path& model_dir,
                                                     const std::vector<FreeRun>& runs);

struct FitRecords {
  std::vector<FreeRun> runs;                        ///< as the files hold them (every M-th sample)
  std::map<std::string, ResidualPsd> residual_psd;  ///< by output name
};
/// What write_fit_records wrote; empty when MODEL/fit/ is absent (a model trained before the
/// files existed). InputError naming the file for a CSV of MODEL/fit/ that is not one of them.
FitRecords read_fit_records(const std::filesystem::path& model_dir);

}  // namespace panto::fit
