// Signal processing used by the statistics of every run kind.
#pragma once

#include <span>
#include <vector>

namespace panto {

/// Zero-phase low-pass filter: a 4th-order Butterworth (two bilinear-transform biquads, the
/// RBJ cookbook form with Q = 1/(2 cos(π/8)), 1/(2 cos(3π/8))) applied forward and backward,
/// so the magnitude response is |H|² (−6 dB at the cut-off) and the phase is zero. The ends
/// are padded by mirror reflection to limit start-up transients; the first and last few
/// 1/cutoff of the output are still edge-affected, so filter more than the window you judge. EN 50317/50318 evaluate
/// contact forces low-passed at 20 Hz. Requires cutoff_Hz < sample_rate_Hz / 2.
std::vector<double> lowpass_zero_phase(const std::vector<double>& x, double sample_rate_Hz,
                                       double cutoff_Hz);
/// The same into `y` (its capacity is kept: a caller that filters many records of one length
/// allocates once); bit-identical to the returning form.
void lowpass_zero_phase(const std::vector<double>& x, double sample_rate_Hz, double cutoff_Hz,
                        std::vector<double>& y);

/// One-sided amplitude spectrum of a signal with its mean removed, Hann-windowed and
/// zero-padded to a power of two (at least 4× the length, for a fine frequency grid).
struct Spectrum {
  std::vector<double> frequency_Hz;
  std::vector<double> amplitude;  ///< in the signal's unit, window gain corrected
};
Spectrum amplitude_spectrum(const std::vector<double>& x, double sample_rate_Hz);

/// Frequency of the largest spectral peak in [f_min_Hz, f_max_Hz], refined by a parabola
/// through the three bins around it. Returns 0 when the band holds no bin.
double dominant_frequency_Hz(const std::vector<double>& x, double sample_rate_Hz,
                             double f_min_Hz, double f_max_Hz);

/// Welch power spectral density (Hann segments, 50 % overlap), one-sided, unit²/Hz.
Spectrum welch_psd(const std::vector<double>& x, double sample_rate_Hz, int segment_length);

/// First harmonic of a sampled signal at a known frequency: x(t) ≈ x̄ + amplitude·sin(2πft + phase),
/// by projection on sin and cos over the largest whole number of periods that ends at the last
/// sample (trapezoid-free: the samples are equally spaced, t_k = t0 + k·dt). `periods` is 0 when
/// the signal is shorter than one period; then amplitude and phase are 0.
struct Harmonic {
  double amplitude = 0;
  double phase_rad = 0;  ///< in (−π, π], relative to sin(2πft)
  double in_phase = 0;   ///< amplitude·cos(phase): the part in phase with sin(2πft)
  double quadrature = 0; ///< amplitude·sin(phase): the part in phase with cos(2πft)
  int periods = 0;
};
Harmonic first_harmonic(const std::vector<double>& x, double t0_s, double dt_s, double f_Hz);

double mean(const std::vector<double>& x);
double mean(std::span<const double> x);
/// Population standard deviation (EN 50317 uses the sample over the whole window).
double std_dev(const std::vector<double>& x);
/// The same from its mean, mean(x), when the caller has it already (one pass instead of two).
double std_dev(const std::vector<double>& x, double mean);
double std_dev(std::span<const double> x, double mean);

}  // namespace panto
