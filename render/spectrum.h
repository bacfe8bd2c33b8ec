// Power spectral density by Welch's method (Welch 1967): the mean-removed signal is cut
// into segments of 2^m samples overlapping by half, each Hann-windowed and transformed by a
// radix-2 FFT; the one-sided density is 2|X_k|² / (f_s Σ w_n²), averaged over segments
// (DC and Nyquist bins not doubled). Units: signal unit² per Hz.
#pragma once

#include <vector>

namespace panto::render {

struct Spectrum {
  std::vector<double> frequency_Hz;
  std::vector<double> psd;  ///< unit²/Hz
  int segment_length = 0;
  int segments = 0;
  /// Frequency of the largest PSD value above `min_frequency_Hz` (skips the DC leakage);
  /// NaN for an empty spectrum.
  double dominant_frequency_Hz(double min_frequency_Hz = 0.0) const;
};

/// Welch PSD of samples taken every `dt_s`; the segment length is the largest power of two
/// not above `max_segment_length` and n/2 (at least 8). Throws panto::InputError for fewer
/// than 16 samples or dt ≤ 0.
Spectrum welch_psd(const std::vector<double>& samples, double dt_s, int max_segment_length = 4096);

}  // namespace panto::render
