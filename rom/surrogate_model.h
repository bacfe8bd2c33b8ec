// The aerodynamic surrogate as data, and its model file. Each output (a body's lift per
// unit span, N/m) is
//   y(t_k) = mean + scale · (G(q) u_k + e_k),   u_k = (motion_k − offset) / scale_in,
// with G the ARX/OE model of rom/arx_model.h in the normalised inputs u and e the AR residual
// of rom/ar_noise.h, both at the model's sample time Ts. A model may also carry the POD of
// field snapshots (rom/pod.h) for reconstructing fields.
//
// The file is a directory:
//   surrogate.json         the schema below (format "panto.surrogate", schema_version)
//   pod_<field>_mean.npy   float32 (points, 1)   per POD field
//   pod_<field>_modes.npy  float32 (points, r)
//   pod_<field>_weights.npy float32 (points, 1)  area weights, 0 at excluded points
// surrogate.json: sample_time_s; inputs [{name, unit, offset, scale}]; outputs [{name, unit,
// mean, scale, model {structure, na, nb[], delay[], a[], b[][], c, with_constant},
// covariance {method, parameters[], matrix[][]}, noise {model, order, coefficients[],
// innovation_variance, sigma}, fit {termination, message, iterations, initial_cost,
// final_cost, time_s, usable, loss, loss_scale}, validation {runs[], fit_percent,
// sigma_ratio, frequency[], bands[]}}]; training_runs [{name, case_hash, samples}]; pod [{field,
// unit, points, modes, energies[], fluctuating_energy, modes_90_percent, modes_99_percent,
// mean_file, modes_file, weights_file, and optionally components[], raster {nx, ny, origin_m[2],
// spacing_m[2]}, arx {sample_time_s, coefficients [as outputs], validation {runs[], field_error,
// projection_error}}}]; calibration {source, base_model, outputs [{name, span_m, target_mean_N,
// target_std_N, mean_before, sigma_before, noise_scale}]} (an absent optional key: none). docs/surrogate.md has every key with its unit.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/json.h"
#include "rom/ar_noise.h"
#include "rom/arx_model.h"
#include "rom/pod.h"

namespace panto::rom {

inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

/// One model input: a motion of the section (a heave, a gap, a velocity), in `unit`.
struct InputChannel {
  std::string name;
  std::string unit;   ///< "m" or "m/s"
  double offset = 0;  ///< the motion the model's input 0 stands for (unit)
  double scale = 1;   ///< the motion per unit of model input (unit)
};

/// What a nonlinear least-squares fit ended with: the essentials of ceres::Solver::Summary
/// (fit/arx_oe.h fills it; an equation-error fit leaves `termination` = "linear least squares").
struct SolverRecord {
  std::string termination;  ///< CONVERGENCE, NO_CONVERGENCE, FAILURE, USER_SUCCESS, USER_FAILURE
  std::string message;
  int iterations = 0;
  double initial_cost = kNotComputed;
  double final_cost = kNotComputed;
  double time_s = 0;
  bool usable = false;
  std::string loss = "l2";  ///< l2 | huber | cauchy
  double loss_scale = 0;    ///< model output units (0 for l2)
  bool operator==(const SolverRecord&) const = default;
};

/// The model's response to one input against a periodic-response estimate at one frequency.
struct FrequencyCheck {
  int input = 0;
  double frequency_Hz = 0;
  double measured_gain = 0, model_gain = 0;
  double gain_ratio = kNotComputed;       ///< model / measured
  double phase_error_rad = kNotComputed;  ///< model − measured, wrapped to (−π, π]
  /// The measured response's own uncertainty: its standard error over its magnitude (from
  /// the period-to-period scatter, fit/periodic.h); also ≈ its phase's standard error in rad.
  double measured_relative_error = kNotComputed;
};

/// The energy of a frequency band of the measured output and of the model's (deterministic
/// part plus a noise realisation), from Welch PSDs; `valid` only when the estimate averaged at
/// least 8 segments and the band holds a bin.
struct BandEnergy {
  double f_min_Hz = 0, f_max_Hz = 0;
  double measured = kNotComputed, model = kNotComputed;  ///< unit²
  int segments = 0;
  bool valid = false;
};

struct ValidationRecord {
  std::vector<std::string> runs;        ///< the runs the metrics were computed on
  /// What fit_percent compares: "record" (the whole series) or "periodic part below F Hz"
  /// (both the measured and the modelled output's periodic part, fit/periodic.h).
  std::string fit_basis = "record";
  double fit_percent = kNotComputed;    ///< 100 (1 − ‖y − ŷ‖/‖y − ȳ‖), free-run ŷ
  double sigma_ratio = kNotComputed;    ///< model_sigma / measured_sigma
  std::vector<FrequencyCheck> frequency;
  std::vector<BandEnergy> bands;
  /// The measured output against the model, in the output's unit: mean and σ (the model's
  /// expected ones: its deterministic part on the run's inputs plus the residual's stationary
  /// variance), and the dominant frequency above the periodic band (the shedding, from a noise
  /// realisation), each NaN where not computed.
  double measured_mean = kNotComputed, model_mean = kNotComputed;
  double measured_sigma = kNotComputed, model_sigma = kNotComputed;
  double measured_peak_Hz = kNotComputed, model_peak_Hz = kNotComputed;
  /// The checked run's flow (a dimensionless model is checked at its speed); NaN: not recorded.
  double speed_mps = kNotComputed, density_kg_per_m3 = kNotComputed;
};

/// A dimensionless model's output at one training speed: its own mean and noise level, which
/// the Reynolds number moves (at_speed interpolates them linearly in U between the training
/// speeds, and holds the nearest one outside them).
struct SpeedPoint {
  double speed_mps = 0;
  double mean = 0;          ///< the output's mean there, model (dimensionless) unit
  double noise_sigma = 0;   ///< σ of the residual there, in units of the output's scale
  bool operator==(const SpeedPoint&) const = default;
};

struct OutputModel {
  std::string name;
  std::string unit = "N/m";
  double mean = 0;   ///< output at the model's input 0 with no noise (less scale·G's constant)
  double scale = 1;  ///< output unit per model output unit
  ArxModel model;
  bool with_constant = false;
  /// Covariance of θ (ArxModel::parameters(with_constant)), model units; empty if not computed.
  Eigen::MatrixXd covariance;
  std::string covariance_method;  ///< e.g. "ceres", "window sandwich", "least squares"
  ArNoise noise;
  SolverRecord fit;
  ValidationRecord validation;
  std::vector<SpeedPoint> by_speed;  ///< dimensionless models: one per training speed (may be empty)
};

/// A model whose loads were calibrated to another source (e.g. a 3D CFD run of the whole
/// pantograph) after the fit: its dynamics (G and the noise's spectrum) stay those identified
/// from the training runs, each calibrated output's mean and noise level are the source's
/// (fit/calibration.h). The outputs' validation records stay those of the fitted model.
struct CalibrationRecord {
  struct Output {
    std::string name;
    double span_m = 0;         ///< the span the sectional output stands for (N/m × span = N)
    double target_mean_N = 0;  ///< the source's mean load on that span
    double target_std_N = 0;   ///< the source's σ of the load on that span (the body held fixed)
    double mean_before = 0;    ///< the output's mean before calibration (its unit)
    double sigma_before = 0;   ///< the noise's σ before calibration (its unit)
    double noise_scale = 1;    ///< the factor on the noise's innovation σ
    bool operator==(const Output&) const = default;
  };
  std::string source;      ///< where the targets come from (a publication, a run)
  std::string base_model;  ///< the fitted model the calibration started from (its description)
  std::vector<Output> outputs;
  bool operator==(const CalibrationRecord&) const = default;
};

struct TrainingRunRecord {
  std::string name;
  std::string case_hash;  ///< of the case file that produced the run, as its library gives it
  long samples = 0;       ///< at the model's sample time
};

/// The raster a POD field lives on, as a hifi composite sampled frame's (hifi/run/sampled_field.h):
/// nx × ny points x_ij = origin + (i Δx, j Δy) in the world (train) frame, numbered i fastest.
struct PodRaster {
  int nx = 0, ny = 0;  ///< 0: the field is not on a raster
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();   ///< point (0, 0)
  Eigen::Vector2d spacing_m = Eigen::Vector2d::Zero();  ///< Δx, Δy
  long size() const { return long(nx) * long(ny); }
  bool operator==(const PodRaster&) const = default;
};

/// POD-ARX (rom/pod_arx.h): the temporal coefficient of each kept mode as one more output of the
/// model's inputs, a_i(t_k) = mean_i + scale_i · (G_i(q) u_k + e_{i,k}), at the frames' sample time.
struct PodArx {
  double sample_time_s = 0;               ///< Ts of the coefficient models (the frames' cadence)
  std::vector<OutputModel> coefficients;  ///< one per kept mode, in mode order; unit: the field's unit·m
  /// The field error of the free run on held-back runs, relative L2 over time (fit/pod_training.h),
  /// and that of the projection onto the kept modes, the best they can do.
  std::vector<std::string> validation_runs;
  double field_error = kNotComputed;
  double projection_error = kNotComputed;
  bool empty() const { return coefficients.empty(); }
};

struct PodField {
  std::string field;  ///< e.g. "p", "u", "velocity"
  std::string unit;
  Pod pod;
  /// The raster fields stacked in the POD vector, one raster long each, in this order (e.g.
  /// "u_mps", "v_mps"); empty: the field alone.
  std::vector<std::string> components{};
  PodRaster raster{};  ///< nx = 0: none
  PodArx arx{};        ///< empty: no POD-ARX
};

/// How a model's channels and time are measured. kPhysical: every channel in its unit, the
/// sample time in s. kDimensionless: trained across speeds, channels over the flow's scales —
/// a displacement (unit "m") over the reference length D, a velocity ("m/s") over the speed U,
/// a force per span ("N/m") over q D (q = ρU²/2: a lift coefficient) — and time in D/U, so the
/// sample time is reduced_sample_time = Ts U / D. at_speed() turns it into the physical model
/// of one speed, which is what a pcs run steps.
enum class SurrogateForm { kPhysical, kDimensionless };

struct SurrogateModel {
  static constexpr int kSchemaVersion = 1;
  std::string description;
  SurrogateForm form = SurrogateForm::kPhysical;
  double sample_time_s = 0;        ///< Ts (kPhysical)
  double reduced_sample_time = 0;  ///< Ts U / D (kDimensionless)
  double reference_length_m = 0;   ///< D (kDimensionless)
  std::vector<InputChannel> inputs;
  std::vector<OutputModel> outputs;
  std::vector<TrainingRunRecord> training_runs;
  std::vector<PodField> pod;
  std::optional<CalibrationRecord> calibration;  ///< none: the loads are the fitted model's
  /// InputError naming the field for: Ts ≤ 0, no output, a model whose input count differs,
  /// a scale ≤ 0, an unstable model, a covariance of another size; for a POD field, a raster
  /// or a POD-ARX that does not match its points or modes.
  void check(const std::string& where = "surrogate") const;
};

/// The calibration record as surrogate.json holds it ({source, base_model, outputs[]}).
Json calibration_json(const CalibrationRecord& c);

/// The physical model of a dimensionless one at flow speed U (m/s) and air density ρ (kg/m³):
/// Ts = reduced_sample_time D/U, input offsets and scales times D ("m") or U ("m/s"), output
/// means and scales times q D ("N/m"). The coefficients, orders and the noise's spectrum are
/// the same (they live in samples and normalised units); with by_speed points the output's
/// mean and the noise's σ are those interpolated at U. A physical model is returned as it is. Throws
/// InputError naming `where` for a speed or density ≤ 0, a channel of another unit.
SurrogateModel at_speed(const SurrogateModel& m, double speed_mps, double density_kg_per_m3,
                        const std::string& where = "surrogate");

/// Writes the directory (created if needed); surrogate.json goes last, atomically.
void write_surrogate(const std::filesystem::path& dir, const SurrogateModel& m);
/// Reads a directory written by write_surrogate. A file that is missing, truncated, not JSON,
/// of another format, of a newer schema_version, with a missing, unknown or ill-typed key, or
/// with a .npy that disagrees with it gives one InputError line naming the file and the key.
SurrogateModel read_surrogate(const std::filesystem::path& dir);

}  // namespace panto::rom
