#include "core/signal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"

namespace panto {
namespace {

std::vector<double> sine(double f_Hz, double fs, int n, double amp = 1.0, double offset = 0.0) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[std::size_t(i)] = offset + amp * std::sin(2 * kPi * f_Hz * i / fs);
  return x;
}

TEST(Signal, LowpassKeepsPassbandAndKillsStopband) {
  const double fs = 1000;
  // 2 Hz passes (|H|² of a 4th-order Butterworth at f/fc = 0.1 is 1 − 1e-8).
  auto lo = lowpass_zero_phase(sine(2, fs, 10000, 1.0, 5.0), fs, 20);
  EXPECT_NEAR(mean(lo), 5.0, 1e-3);
  EXPECT_NEAR(std_dev(lo), 1 / std::sqrt(2.0), 2e-3);
  // 200 Hz is a decade above the cut-off: |H|² = 1/(1 + 10^8) ≈ 1e-8.
  auto hi = lowpass_zero_phase(sine(200, fs, 10000), fs, 20);
  EXPECT_LT(std_dev(std::vector<double>(hi.begin() + 500, hi.end() - 500)), 1e-6);
  EXPECT_LT(std_dev(hi), 0.02);  // edges: mirror padding keeps the level, not the phase
  // At the cut-off the zero-phase response is |H|² = 1/2.
  auto at = lowpass_zero_phase(sine(20, fs, 20000), fs, 20);
  EXPECT_NEAR(std_dev(std::vector<double>(at.begin() + 5000, at.end() - 5000)) * std::sqrt(2.0), 0.5, 0.01);
}

TEST(Signal, DominantFrequencyOfSineIsFound) {
  const double fs = 500;
  auto x = sine(14.992, fs, 5000);
  auto y = sine(3.0, fs, 5000, 0.2);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += y[i];
  // Parabolic interpolation on a 4× zero-padded Hann spectrum: error ≪ the bin (0.025 Hz).
  EXPECT_NEAR(dominant_frequency_Hz(x, fs, 0.5, 50), 14.992, 0.01);
  EXPECT_NEAR(dominant_frequency_Hz(x, fs, 0.5, 5), 3.0, 0.01);
}

// The FFT planner is kept between calls: a spectrum is the same whatever was transformed before.
TEST(Signal, SpectrumDoesNotDependOnEarlierCalls) {
  const auto x = sine(7.3, 250, 3000, 1.5, 0.2);
  const Spectrum first = amplitude_spectrum(x, 250);
  amplitude_spectrum(sine(1.0, 100, 700), 100);
  welch_psd(sine(3.0, 100, 5000), 100, 500);
  const Spectrum again = amplitude_spectrum(x, 250);
  EXPECT_EQ(first.frequency_Hz, again.frequency_Hz);
  EXPECT_EQ(first.amplitude, again.amplitude);
}

TEST(Signal, StdDevFromAGivenMeanIsTheSame) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(std_dev(x), std::sqrt(1.25));  // population: (2.25 + 0.25 + 0.25 + 2.25) / 4
  const auto y = sine(3.1, 100, 1001, 0.7, 12.0);
  EXPECT_EQ(std_dev(y, mean(y)), std_dev(y));
}

TEST(Signal, WelchPsdIntegratesToVariance) {
  const double fs = 200;
  auto x = sine(10, fs, 20000, 2.0);
  const Spectrum s = welch_psd(x, fs, 1024);
  double var = 0;
  for (std::size_t k = 0; k < s.amplitude.size(); ++k) var += s.amplitude[k] * fs / 1024;
  EXPECT_NEAR(var, 2.0, 0.02);  // A²/2
}

TEST(Signal, FirstHarmonicRecoversAmplitudeAndPhase) {
  // x = 0.3 + 1.5 sin(ωt + 2.0) + 0.4 sin(3ωt) + 0.2 sin(2.3ωt), sampled from t0 = 7.01 s over
  // 10.6 periods: the 10 whole periods that end at the last sample are projected, so the third
  // harmonic drops out exactly and the off-harmonic tone leaves an error below 1 %.
  const double f = 0.8, dt = 0.005, t0 = 7.01;
  std::vector<double> x;
  for (int k = 0; k < int(10.6 / f / dt); ++k) {
    const double w = 2 * kPi * f, t = t0 + k * dt;
    x.push_back(0.3 + 1.5 * std::sin(w * t + 2.0) + 0.4 * std::sin(3 * w * t) + 0.2 * std::sin(2.3 * w * t));
  }
  const Harmonic h = first_harmonic(x, t0, dt, f);
  EXPECT_EQ(h.periods, 10);
  EXPECT_NEAR(h.amplitude, 1.5, 0.015);
  EXPECT_NEAR(h.phase_rad, 2.0, 0.01);
  EXPECT_NEAR(h.in_phase, 1.5 * std::cos(2.0), 0.015);
  EXPECT_NEAR(h.quadrature, 1.5 * std::sin(2.0), 0.015);
  EXPECT_EQ(first_harmonic(std::vector<double>(100, 1.0), 0, dt, f).periods, 0);  // shorter than a period
}

}  // namespace
}  // namespace panto
