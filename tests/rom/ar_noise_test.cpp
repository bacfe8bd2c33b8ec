#include "rom/ar_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace panto::rom {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTs = 1e-3;  // 1 kHz, Nyquist 500 Hz

// A sharp spectral peak like a shedding peak: poles r e^{±iω0}, r = 0.99, f0 = 50 Hz.
ArNoise sharp_peak() {
  const double r = 0.99, w0 = 2 * kPi * 50 * kTs;
  Eigen::Vector2d phi(2 * r * std::cos(w0), -r * r);
  return ArNoise(phi, 1.0);
}

// AR(2) variance in closed form (Box & Jenkins, "Time Series Analysis", §3.2.4):
// σ² = (1 − φ2) σ_w² / ((1 + φ2) ((1 − φ2)² − φ1²)); the peak of its spectrum is at
// cos ω = φ1 (φ2 − 1) / (4 φ2) (the minimum of |A(e^{iω})|²).
TEST(ArNoise, VarianceAndPeakOfAnAr2AreTheClosedForms) {
  const ArNoise n = sharp_peak();
  const double p1 = n.coefficients()(0), p2 = n.coefficients()(1);
  EXPECT_NEAR(n.variance(), (1 - p2) / ((1 + p2) * ((1 - p2) * (1 - p2) - p1 * p1)), 1e-10 * n.variance());
  const double f_peak = std::acos(p1 * (p2 - 1) / (4 * p2)) / (2 * kPi * kTs);
  EXPECT_NEAR(n.peak_frequency_Hz(kTs), f_peak, 1e-3);  // grid 0.025 Hz, refined by the parabola
  // The one-sided PSD integrates to the variance (midpoint rule on 2·10⁵ bins, the peak's
  // half-width (1 − r)/(π Ts) ≈ 3 Hz spans ~1300 of them).
  const int bins = 200000;
  double sum = 0;
  for (int i = 0; i < bins; ++i) sum += n.psd((i + 0.5) * 500.0 / bins, kTs);
  EXPECT_NEAR(sum * 500.0 / bins, n.variance(), 1e-6 * n.variance());
}

// A Burg fit to 2·10⁵ samples of the process gives back its σ and its peak. Tolerances: the
// relative standard error of a sample σ of this process is √(Σ_k ρ_k² / (2N)) ≈ √(50/4e5) ≈ 1.1 %
// (Σ ρ_k² ≈ (1 + r²)/(2(1 − r²)) ≈ 50); the fitted model's σ carries that error, the simulated
// series from another seed its own: 5 % is more than three of the combined 1.6 %. The peak's
// spread over 20 seeds was 0.03 Hz (measured while writing the test): 0.2 Hz.
TEST(ArNoise, BurgFitReproducesSigmaAndPeakFrequency) {
  const ArNoise truth = sharp_peak();
  const Eigen::VectorXd x = truth.simulate(200000, 7);
  const ArNoise fitted = ArNoise::fit_burg({x}, 2);
  EXPECT_NEAR(fitted.sigma() / truth.sigma(), 1.0, 0.05);
  EXPECT_NEAR(fitted.peak_frequency_Hz(kTs), truth.peak_frequency_Hz(kTs), 0.2);
  for (int m = 0; m < 2; ++m) EXPECT_LT(std::abs(fitted.reflection()(m)), 1.0);
  const Eigen::VectorXd again = fitted.simulate(200000, 8);
  const double sd = std::sqrt((again.array() - again.mean()).square().mean());
  EXPECT_NEAR(sd / truth.sigma(), 1.0, 0.05);
  // A higher order fits the same process: the extra reflection coefficients are near 0
  // (their standard error is 1/√N ≈ 0.002).
  const ArNoise four = ArNoise::fit_burg({x}, 4);
  EXPECT_LT(std::abs(four.reflection()(2)), 0.01);
  EXPECT_LT(std::abs(four.reflection()(3)), 0.01);
}

// Segments are fitted together without lags across their ends: the same series cut in two
// gives nearly the fit of the whole (one lag pair fewer per cut).
TEST(ArNoise, SegmentsAreFittedTogether) {
  const Eigen::VectorXd x = sharp_peak().simulate(40000, 3);
  const ArNoise whole = ArNoise::fit_burg({x}, 2);
  const ArNoise cut = ArNoise::fit_burg({x.head(20000), x.tail(20000)}, 2);
  EXPECT_NEAR(cut.coefficients()(0), whole.coefficients()(0), 1e-3);
  EXPECT_NEAR(cut.coefficients()(1), whole.coefficients()(1), 1e-3);
  EXPECT_THROW(ArNoise::fit_burg({x.head(2)}, 2), InputError);
}

TEST(ArNoise, SameSeedSameSeriesBitForBit) {
  const ArNoise n = sharp_peak();
  EXPECT_EQ(n.simulate(5000, 42), n.simulate(5000, 42));
  EXPECT_NE(n.simulate(5000, 42), n.simulate(5000, 43));
}

// The start is stationary: over 4000 seeds the first values have the process variance and
// the lag-one covariance ρ1 σ² with ρ1 = φ1/(1 − φ2). Standard error of a variance from 4000
// Gaussian draws: √(2/4000) = 2.2 %; 8 % is more than three.
TEST(ArNoise, StartIsInTheStationaryDistribution) {
  const ArNoise n = sharp_peak();
  const int seeds = 4000;
  double s00 = 0, s11 = 0, s01 = 0;
  for (int s = 0; s < seeds; ++s) {
    const ArNoise::State st = n.start(std::mt19937_64(std::uint64_t(s)));
    s00 += st.past(1) * st.past(1);  // e_0
    s11 += st.past(0) * st.past(0);  // e_1
    s01 += st.past(0) * st.past(1);
  }
  const double var = n.variance(), rho1 = n.coefficients()(0) / (1 - n.coefficients()(1));
  EXPECT_NEAR(s00 / seeds / var, 1.0, 0.08);
  EXPECT_NEAR(s11 / seeds / var, 1.0, 0.08);
  EXPECT_NEAR(s01 / seeds / var, rho1, 0.08);
}

TEST(ArNoise, SavedStateContinuesBitForBit) {
  const ArNoise n = sharp_peak();
  ArNoise::State a = n.start(std::mt19937_64(5));
  for (int k = 0; k < 100; ++k) n.step(a);
  std::stringstream record;
  n.save(record, a);
  ArNoise::State b = n.start(std::mt19937_64(999));
  n.load(record, b);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(n.step(a), n.step(b)) << k;
}

TEST(ArNoise, NonStationaryCoefficientsAreRefused) {
  EXPECT_THROW(ArNoise(Eigen::Vector2d(1.5, -0.4), 1.0, "outputs[0].noise"), InputError);  // a pole at 1.1
  EXPECT_THROW(ArNoise(Eigen::VectorXd::Constant(1, 0.5), -1.0), InputError);
  EXPECT_EQ(ArNoise().sigma(), 0.0);
}

}  // namespace
}  // namespace panto::rom
