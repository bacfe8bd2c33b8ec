// Validation metrics of a fitted output model on runs it has not seen:
//  - fit % (MATLAB System Identification Toolbox `compare`, normalised root-mean-square):
//    100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖), ŷ the free run: 100 is perfect, 0 is no better than the mean;
//  - gain and phase errors at given frequencies against a periodic-response estimate: with an
//    input periodic in P samples, input and output averaged over the whole periods after a
//    transient, their DFTs at the harmonic h = f P Ts give Ĝ = Y_h / U_h (Pintelon & Schoukens,
//    "System Identification: A Frequency Domain Approach", 2nd ed. 2012, §2.4). For several
//    inputs it is the response to the input named, valid where only that input excites f;
//  - σ ratio σ(ŷ + e)/σ(y), e a realisation of the residual model: the surrogate's spread;
//  - PSD band energies ∫_band S df of y and of ŷ + e (Welch, Hann, 50 % overlap, per run and
//    averaged by segments), reported only where the average holds ≥ 8 segments and the band at
//    least one bin: fewer segments leave a band energy uncertain by more than ~35 %.
#pragma once

#include <complex>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "fit/training_set.h"
#include "rom/ar_noise.h"
#include "rom/arx_model.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

inline constexpr int kMinWelchSegments = 8;

double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model);
/// σ(y_model)/σ(y), population standard deviations.
double sigma_ratio(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model);

struct PeriodicEstimate {
  double frequency_Hz = 0;
  std::complex<double> input, output;  ///< period-averaged DFT coefficients (unnormalised)
  int periods = 0;                     ///< averaged
  std::complex<double> response() const { return output / input; }
};
/// Frequencies must be harmonics of 1/(P Ts) below Nyquist (InputError otherwise); the first
/// `skip_periods` periods are dropped (transient); InputError if no whole period is left.
std::vector<PeriodicEstimate> periodic_response(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double sample_time_s,
                                                int period_samples, int skip_periods,
                                                const std::vector<double>& frequencies_Hz);
std::vector<rom::FrequencyCheck> frequency_errors(const rom::ArxModel& model, int input, double sample_time_s,
                                                  const std::vector<PeriodicEstimate>& measured);

struct Band {
  double f_min_Hz = 0, f_max_Hz = 0;
};
/// Band energies of each pair (y_runs[r], model_runs[r]) of equally long series.
std::vector<rom::BandEnergy> band_energies(const std::vector<Eigen::VectorXd>& y_runs,
                                           const std::vector<Eigen::VectorXd>& model_runs, double sample_time_s,
                                           int segment_length, const std::vector<Band>& bands);

struct ValidationSettings {
  int segment_length = 256;      ///< Welch segment, samples
  std::vector<Band> bands;
  std::uint64_t noise_seed = 1;  ///< of the residual realisation (run r uses noise_seed + r)
  /// Periodic-response check on the first validation run (a forced-motion run): the input it
  /// concerns (−1: none), its period and the periods of transient to skip.
  int periodic_input = -1;
  int period_samples = 0;
  int skip_periods = 1;
  std::vector<double> frequencies_Hz;
};

/// The metrics of output `output` of `validation` (normalised with `scaling`, which turns band
/// energies and gains back into physical units; nullptr: report in the set's units).
rom::ValidationRecord validate(const TrainingSet& validation, int output, const rom::ArxModel& model,
                               const rom::ArNoise& noise, const ValidationSettings& settings,
                               const ChannelScaling* scaling = nullptr);

}  // namespace panto::fit
