#include "fit/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"
#include "fit/arx_ls.h"
#include "fit/arx_oe.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {

constexpr double kPi = std::numbers::pi;

// 100 (1 − ‖y − ŷ‖/‖y − ȳ‖) by hand: y = (1, 2, 3, 4) has ‖y − ȳ‖ = √5.
TEST(Validation, FitPercentIsTheNormalisedRmsFit) {
  const Eigen::Vector4d y(1, 2, 3, 4);
  EXPECT_DOUBLE_EQ(fit_percent(y, y), 100.0);
  EXPECT_NEAR(fit_percent(y, Eigen::Vector4d::Constant(2.5)), 0.0, 1e-14);
  EXPECT_NEAR(fit_percent(y, y + Eigen::Vector4d(1, 0, 0, 0)), 100.0 * (1 - 1 / std::sqrt(5.0)), 1e-12);
  EXPECT_DOUBLE_EQ(sigma_ratio(y, 2 * y), 2.0);
}

// A multisine on input 1 periodic in P = 200 samples (harmonics 3, 10 and 25, i.e. 15, 50 and
// 125 Hz at Ts = 1 ms), input 2 at rest, no noise: after two periods of transient (0.84^400
// is nothing) the period-averaged DFT ratio is the model's own G, so gain ratio 1 and phase
// error 0 to round-off; a model with 10 % more gain in B shows a ratio of 1.1.
TEST(Validation, PeriodicResponseGivesTheTransferFunction) {
  const double Ts = 1e-3;
  const int P = 200, periods = 6;
  const rom::ArxModel truth = testing::true_system();
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(P * periods, 2);
  const int harmonics[] = {3, 10, 25};
  const double phases[] = {0.3, 2.0, -1.1};
  for (int k = 0; k < P * periods; ++k)
    for (int h = 0; h < 3; ++h) u(k, 0) += std::cos(2 * kPi * harmonics[h] * k / P + phases[h]);
  const Eigen::VectorXd y = truth.simulate(u, Eigen::VectorXd::Zero(2));
  const std::vector<double> f = {15.0, 50.0, 125.0};
  const auto est = periodic_response(u.col(0), y, Ts, P, 2, f);
  ASSERT_EQ(est.size(), 3u);
  EXPECT_EQ(est[0].periods, 4);
  const auto checks = frequency_errors(truth, 0, Ts, est);
  for (const auto& c : checks) {
    EXPECT_NEAR(c.gain_ratio, 1.0, 1e-10) << c.frequency_Hz;
    EXPECT_NEAR(c.phase_error_rad, 0.0, 1e-10) << c.frequency_Hz;
    EXPECT_NEAR(c.model_gain, std::abs(truth.frequency_response(0, c.frequency_Hz, Ts)), 1e-12);
  }
  std::vector<Eigen::VectorXd> b = truth.b();
  b[0] *= 1.1;
  const rom::ArxModel louder(truth.orders(), truth.a(), b);
  for (const auto& c : frequency_errors(louder, 0, Ts, est)) {
    EXPECT_NEAR(c.gain_ratio, 1.1, 1e-10);
    EXPECT_NEAR(c.phase_error_rad, 0.0, 1e-10);
  }
  EXPECT_THROW(periodic_response(u.col(0), y, Ts, P, 2, {12.5}), InputError);  // not a harmonic of 5 Hz
  EXPECT_THROW(periodic_response(u.col(0), y, Ts, P, 6, f), InputError);       // no period left
}

// White noise of variance 4 at 1 kHz has the one-sided PSD 2σ²/fs = 0.008 /Hz: the band
// 100–200 Hz holds σ² · 100/500 = 0.8 (bin edges: 101 bins of 3.9 Hz from 101.6 to 199.2 Hz
// hold 26 bins = 101.6 Hz: 0.8125). Welch with 256-sample segments on 20000 samples averages
// 155 segments; a band of 26 bins then has a relative standard error of about
// 1/√(26 · 155 / 1.9) ≈ 2 % (1.9: the 50 %-overlap Hann correlation); 8 % is four of it.
// 1000 samples give only 6 segments: the band is reported as not valid.
TEST(Validation, BandEnergiesNeedEightSegments) {
  std::mt19937_64 engine(17);
  std::normal_distribution<double> normal(0.0, 2.0);
  Eigen::VectorXd x(20000), m(20000);
  for (int k = 0; k < 20000; ++k) {
    x(k) = normal(engine);
    m(k) = 0.5 * normal(engine);
  }
  const auto e = band_energies({x}, {m}, 1e-3, 256, {{100, 200}});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].segments, 155);
  EXPECT_TRUE(e[0].valid);
  const double expected = 0.008 * 26 * 1000.0 / 256;
  EXPECT_NEAR(e[0].measured / expected, 1.0, 0.08);
  EXPECT_NEAR(e[0].model / (expected / 4), 1.0, 0.08);
  const auto few = band_energies({x.head(1000)}, {m.head(1000)}, 1e-3, 256, {{100, 200}});
  EXPECT_EQ(few[0].segments, 6);
  EXPECT_FALSE(few[0].valid);
  EXPECT_TRUE(std::isnan(few[0].measured));
  // Several runs average by segments: two halves give the same segment count less one gap each.
  const auto halves = band_energies({x.head(10000), x.tail(10000)}, {m.head(10000), m.tail(10000)}, 1e-3, 256, {{100, 200}});
  EXPECT_EQ(halves[0].segments, 2 * 77);
  EXPECT_NEAR(halves[0].measured / e[0].measured, 1.0, 0.02);
}

// End to end on runs the fit has not seen: fit the known system under coloured noise (OE),
// fit the AR residual to its simulation residual, validate on two fresh runs. The free run
// explains the deterministic part: fit % = 100 (1 − σ_v/σ_y) ≈ 100 (1 − 1/5) = 80; with the
// residual model added the σ ratio is near 1 and band energies match within their Welch
// uncertainty plus the fit's.
TEST(Validation, ValidateOnUnseenRuns) {
  const TrainingSet train = testing::make_set(8000, 31, testing::Disturbance::kOutputColoured, 1.0);
  const TrainingSet valid = testing::make_set(6000, 32, testing::Disturbance::kOutputColoured, 1.0, 2);
  const OeResult oe = fit_arx_oe(train, 0, fit_arx_ls(train, 0, testing::true_orders()).model, false);
  const TrainingRun& run = train.runs()[0];
  const Eigen::VectorXd residual = run.y.col(0) - oe.model.simulate(run.u, run.y.col(0));
  const rom::ArNoise noise = rom::ArNoise::fit_burg({residual.tail(run.samples() - 2)}, 2);
  EXPECT_NEAR(noise.sigma(), 1.0, 0.1);  // σ_v
  ValidationSettings s;
  s.bands = {{0.5, 20}, {20, 100}, {100, 400}};
  const rom::ValidationRecord v = validate(valid, 0, oe.model, noise, s);
  EXPECT_EQ(v.runs, (std::vector<std::string>{"run0", "run1"}));
  EXPECT_NEAR(v.fit_percent, 80.0, 3.0);
  EXPECT_NEAR(v.sigma_ratio, 1.0, 0.05);
  ASSERT_EQ(v.bands.size(), 3u);
  for (const auto& b : v.bands) {
    EXPECT_TRUE(b.valid);
    EXPECT_NEAR(b.model / b.measured, 1.0, 0.2) << b.f_min_Hz;
  }
}

}  // namespace
}  // namespace panto::fit
