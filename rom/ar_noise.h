// The surrogate's coloured stochastic residual: the part of a body's lift the linear model
// in the motions does not explain (vortex shedding, turbulence), modelled as an
// autoregressive process driven by seeded white Gaussian noise,
//   e_k = Σ_{i=1..p} φ_i e_{k−i} + w_k,   w_k ~ N(0, σ_w²) independent,
// with one-sided power spectral density S(f) = 2 σ_w² Ts / |1 − Σ φ_i e^{−i2πf i Ts}|²
// (0 < f < 1/(2Ts)), whose peaks are the shedding peaks, and variance
// σ² = σ_w² / Π(1 − κ_m²) (κ the reflection coefficients, rom/reflection.h).
//
// Fitted by Burg's method (Burg 1975; Kay, "Modern Spectral Estimation", 1988, §7.4), which
// yields |κ_m| ≤ 1 by construction (Cauchy–Schwarz), so the fitted process is stable; a
// fitted κ is kept inside 1 − 1e-9. Valid for a stationary, Gaussian residual; it leaves out
// non-Gaussian statistics (skewness of separated-flow lift), slow modulation of the shedding
// amplitude beyond what the AR spectrum holds, and correlation between outputs (each output
// has its own independent process).
#pragma once

#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

/// A standard normal deviate from two draws of the engine (Box–Muller, cosine branch only):
/// no cached second value, so an engine's state alone fixes every later deviate, and the
/// same seed gives the same series with any standard library (mt19937_64 is fully specified).
double standard_normal(std::mt19937_64& engine);

class ArNoise {
 public:
  /// No noise: order 0, σ_w = 0.
  ArNoise() = default;
  /// φ_1..φ_p and σ_w²; throws InputError naming `field` if the process is not stationary
  /// (some |κ| ≥ 1) or the variance is negative.
  ArNoise(Eigen::VectorXd phi, double innovation_variance, const std::string& field = "noise");

  /// Burg estimate of order p from one or more segments (each with its own mean removed; lags
  /// never cross a segment's ends). Throws InputError if the segments hold ≤ p samples.
  static ArNoise fit_burg(const std::vector<Eigen::VectorXd>& segments, int order);

  int order() const { return int(phi_.size()); }
  const Eigen::VectorXd& coefficients() const { return phi_; }
  /// κ_1..κ_p (|κ| < 1).
  const Eigen::VectorXd& reflection() const { return kappa_; }
  double innovation_variance() const { return innovation_variance_; }
  /// σ² of the stationary process.
  double variance() const;
  double sigma() const { return std::sqrt(variance()); }
  /// One-sided PSD at f, unit²/Hz.
  double psd(double frequency_Hz, double sample_time_s) const;
  /// The frequency of the largest PSD value in (0, 1/(2Ts)), on a grid of `points` refined by
  /// a parabola through the three points around the maximum.
  double peak_frequency_Hz(double sample_time_s, int points = 20000) const;

  /// A realisation in progress: the last p values (newest first) and the engine.
  struct State {
    Eigen::VectorXd past;
    std::mt19937_64 engine;
  };
  /// Starts a realisation exactly in the stationary distribution: e_0..e_{p−1} drawn from the
  /// successive predictors of orders 0..p−1 with their prediction-error variances (no burn-in).
  State start(std::mt19937_64 engine) const;
  double step(State& s) const;
  /// n samples from `start(std::mt19937_64(seed))`.
  Eigen::VectorXd simulate(Eigen::Index n, std::uint64_t seed) const;

  /// The state as bytes (the engine's standard text form, then the past values); `load` reads
  /// it back exactly and throws std::runtime_error for a record of another order.
  void save(std::ostream& o, const State& s) const;
  void load(std::istream& i, State& s) const;

 private:
  Eigen::VectorXd phi_, kappa_;
  double innovation_variance_ = 0;
};

}  // namespace panto::rom
