// POD-ARX from hifi runs: the POD of their composite sampled fields (RUN/sampled/*.vti,
// hifi/run/sampled_field.h) and one ARX model per kept mode's temporal coefficient, driven by the
// motion inputs of the surrogate's force model (rom/pod_arx.h), with its field error on
// held-back runs.
//
// Snapshots. The fields named (e.g. u_mps and v_mps) of a frame are stacked into one vector:
// field f at raster point p is row f·N + p (N = nx·ny), and every row weighs the raster cell's
// area Δx·Δy (rom/pod.h's inner product). A point that is masked (inside a body or uncovered)
// in ANY frame of ANY training run is excluded from the POD, in every field. The bodies move in
// these runs: a point inside a body in one frame is flow in another, and its value, 0 while
// masked, would jump each time the body crosses it; kept, those jumps would fill the leading
// modes with the body's motion. The region the bodies sweep is therefore left out of the modes
// (0 there), and so is its flow.
//
// Coefficients. a(t_j) solves min_a ‖x_j − x̄ − Φ a‖_w' with w' the POD weights less the points
// masked in any frame of that run (gappy POD, Everson & Sirovich, J. Opt. Soc. Am. A 12, 1995):
// a_i = ⟨φ_i, x_j − x̄⟩_w for a training run (w' = w there), and a held-back run whose bodies
// reach points the training bodies did not is fitted on its own flow points only. The inputs
// (the surrogate's motion channels, SurrogateModel::inputs, in physical units) are interpolated
// linearly onto the frame times; the frames must be evenly spaced, and their spacing is the
// coefficient models' sample time. Each coefficient, normalised by its training mean and
// standard deviation (the inputs by the force model's offsets and scales), gets its orders by
// AIC over the grid (fit/order_selection.h), the least-squares ARX fit (fit/arx_ls.h), optionally
// the output-error refinement (fit/arx_oe.h; its warm-up at most a quarter of the longest run,
// as runs hold a few hundred frames) and an AR residual (fit/surrogate_fit.h). The models
// have a constant: the inputs' offsets come from the force model's training runs, not from these
// frames, so a coefficient's mean (0 over the training frames) is not its value at input 0.
//
// Field error on held-back runs, relative L2 over time:
//   E = sqrt( Σ_t ‖x_t − x̂_t‖²_w' / Σ_t ‖x_t − x̄‖²_w' ),   ‖f‖²_w' = Σ_p w'_p f_p²,
// summed over the frames t of all the runs together, in each run from frame n0 on (n0 the
// longest lag of the coefficient models: the first n0 frames start the free run); x_t the
// measured frame, x̄ the POD mean, w' as above for that run. x̂_t is
//   - POD-ARX: x̄ + Σ_i â_i(t) φ_i, â the coefficient models' free run on the run's inputs
//     (rom::simulate_pod_coefficients) started from the first n0 measured coefficients;
//   - projection: x̄ + Σ_i a_i(t) φ_i with the measured coefficients: the best the r modes can
//     do, E_proj ≤ 1.
// E = 0 is exact; E = 1 is no better than the mean field.
//
// Leaves out: the flow in the swept region (above), fields on moving grids (the raster is
// fixed in the world frame), and frames at uneven times (an adaptive time step).
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/json.h"
#include "fit/arx_oe.h"
#include "fit/training_set.h"
#include "rom/pod.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

/// A run's motions with their times: the model inputs (one column per SurrogateModel input, its
/// physical unit) at time_s (strictly increasing).
struct InputSeries {
  Eigen::VectorXd time_s;
  Eigen::MatrixXd u;
};

/// A TrainingRun's inputs as a series: row k at first_time_s + k · sample_time_s.
InputSeries input_series(const TrainingRun& run, double first_time_s, double sample_time_s);

/// The series at `time_s` by linear interpolation. InputError naming `what` for a time outside
/// the series by more than 1e-9 s + 1e-6 of its first step, or a series that is not increasing.
Eigen::MatrixXd interpolate_inputs(const InputSeries& series, const Eigen::VectorXd& time_s, const std::string& what);

/// The composite sampled frames of one run as POD snapshots.
struct SampledFrames {
  std::string run;                  ///< the run directory's name
  std::vector<std::string> fields;  ///< stacked in this order
  rom::PodRaster raster;
  Eigen::VectorXd time_s;           ///< per frame: its TimeValue
  std::vector<long> steps;
  Eigen::MatrixXd snapshots;        ///< (fields · N) × frames; field f at point p is row f·N + p
  std::vector<bool> masked;         ///< per row: its point is masked (body, uncovered) in some frame
  Eigen::Index frames() const { return snapshots.cols(); }
};

/// RUN/sampled/sampled.pvd's frames from start_s to end_s (both included), every `every`-th of
/// them from the first. InputError naming the run or the file for: no sampled.pvd, fewer than 2
/// frames chosen, a field name the frames do not hold, frames on different rasters.
SampledFrames load_sampled_frames(const std::filesystem::path& run_dir, const std::vector<std::string>& fields,
                                  double start_s = 0, int every = 1,
                                  double end_s = std::numeric_limits<double>::infinity());

/// The POD of the frames of `runs` together (same fields and raster: InputError naming the run
/// otherwise): weights Δx·Δy, excluded the rows masked in any run, at most `max_modes` modes
/// (−1: every mode of non-zero energy).
rom::Pod sampled_pod(const std::vector<SampledFrames>& runs, int max_modes = -1);

/// The coefficients of the first r modes of `pod` (r = −1: all kept) in each frame of `frames`
/// (frames × r), fitted on the points the POD and this run both see (the file comment).
Eigen::MatrixXd pod_coefficients(const rom::Pod& pod, const SampledFrames& frames, int r = -1);

/// The two sums of E (the file comment) over the columns of `measured` and `modelled` (points ×
/// frames), with `mean` x̄ and `weights` w'.
struct FieldErrorSums {
  double error = 0;      ///< Σ_t ‖x_t − x̂_t‖²_w'
  double reference = 0;  ///< Σ_t ‖x_t − x̄‖²_w'
  long frames = 0;
  FieldErrorSums& operator+=(const FieldErrorSums& o);
  /// sqrt(error / reference); NaN with no frames or a zero reference.
  double relative() const;
};
FieldErrorSums field_error_sums(const Eigen::MatrixXd& measured, const Eigen::MatrixXd& modelled, const Eigen::VectorXd& mean,
                                const Eigen::VectorXd& weights);

struct FieldError {
  std::vector<std::string> runs;
  long frames = 0;  ///< counted (each run from frame n0 on)
  double pod_arx = std::numeric_limits<double>::quiet_NaN();     ///< E of the POD-ARX free run
  double projection = std::numeric_limits<double>::quiet_NaN();  ///< E of the projection: the best r modes can do
};

/// E of the POD-ARX of `field` (a POD field of `model` with POD-ARX models) and of its
/// projection on `runs`, inputs[k] the motions of runs[k]. InputError for runs of other fields,
/// raster or frame spacing than the field's, or inputs that do not cover the frames.
FieldError field_error(const rom::SurrogateModel& model, const rom::PodField& field, const std::vector<SampledFrames>& runs,
                       const std::vector<InputSeries>& inputs);

/// How each coefficient is identified.
struct PodArxSettings {
  std::vector<int> na{1, 2, 3, 4}, nb{1, 2, 3};  ///< order grids (AIC picks one per coefficient)
  std::vector<int> delays;                        ///< one per input; empty: 0 for each
  bool output_error = true;                       ///< refine by the Ceres output-error fit
  RobustLoss loss = RobustLoss::kHuber;           ///< of the output-error fit
  int noise_order = 0;                            ///< AR residual per coefficient (0: none)
  double max_pole_radius = 1;                     ///< as OeSettings::max_pole_radius
};

/// One rom::OutputModel per output of `coefficients` (a set in physical units: the model's input
/// channels, the coefficients as outputs), its inputs normalised by `inputs`' offsets and scales
/// and each output by its mean and standard deviation over the set. With `validation` (the
/// same channels), each model's validation record (fit % of the free run, σ ratio). InputError
/// for a set of another input count or no stable order for a coefficient.
std::vector<rom::OutputModel> fit_coefficient_models(const TrainingSet& coefficients, const std::vector<rom::InputChannel>& inputs,
                                                     const PodArxSettings& settings, const TrainingSet* validation = nullptr);

/// A hifi run with sampled fields and its motions.
struct PodRun {
  std::filesystem::path dir;  ///< the run directory (sampled/sampled.pvd)
  InputSeries inputs;         ///< its motions (the model's inputs) over the frames chosen
  /// The frames used: from start_s (NaN: PodTrainSettings::start_s) to end_s; a part of one run
  /// may train and another part be held back.
  double start_s = std::numeric_limits<double>::quiet_NaN();
  double end_s = std::numeric_limits<double>::infinity();
};

/// What train_pod_arx fits: one POD field with its POD-ARX.
struct PodTrainSettings {
  std::vector<PodRun> runs;             ///< training runs
  std::vector<PodRun> validation_runs;  ///< held back: the field error, never fitted
  std::string name = "velocity";        ///< PodField::field
  std::string unit = "m/s";             ///< of the fields stacked
  std::vector<std::string> fields{"u_mps", "v_mps"};  ///< sampled-frame arrays, stacked in this order
  double start_s = 0;                   ///< frames from here (the transient before is dropped)
  int every = 1;                        ///< every k-th frame
  int modes = 0;                        ///< modes kept; 0: the fewest holding energy_fraction
  double energy_fraction = 0.99;        ///< of the fluctuating energy, in (0, 1]
  PodArxSettings arx;
};

struct PodTrainReport {
  rom::PodField field;          ///< as added to the model
  long frames = 0;              ///< training frames
  long excluded_points = 0;     ///< raster points left out (masked in some training frame)
  Eigen::VectorXd cumulative_energy_fraction;  ///< over every mode of non-zero energy
  int modes_90_percent = -1, modes_99_percent = -1;  ///< of the fluctuating energy
  double pod_time_s = 0;        ///< the SVD alone
  double fit_time_s = 0;        ///< the coefficient models
  FieldError validation;        ///< on validation_runs (NaN without)
  Json summary;                 ///< the numbers above and per coefficient its orders and fit
};

/// Loads the runs, computes the POD, keeps its modes, fits the POD-ARX and checks it on the
/// held-back runs; appends the PodField to `model`, whose inputs (the force model's channels and
/// scaling) drive it. InputError for a model without inputs, runs whose inputs have another
/// width, bad settings (named), and whatever the loaders report. `progress(line)` gets a line
/// per stage.
PodTrainReport train_pod_arx(const PodTrainSettings& settings, rom::SurrogateModel& model,
                             const std::function<void(const std::string&)>& progress = {});

}  // namespace panto::fit
