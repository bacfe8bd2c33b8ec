#include "fit/periodic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"
#include "fit/surrogate_check.h"
#include "fit/training_set.h"
#include "rom/surrogate_model.h"

namespace panto::fit {
namespace {

constexpr double kPi = std::numbers::pi;

// A period of 0.1 s sampled every 1.8e-4 s (555.6 samples a period, as the 250 km/h runs at
// the surrogate's reduced sample time): the least-squares harmonics hold the lines though no
// period is a whole number of samples. The 900 Hz line above the band leaks into them by
// 2e-4 of its amplitude (measured: 2.8e-5 of 0.2), and into the part's values by 4e-3 (7e-4).
TEST(PeriodicPart, RecoversTheLinesOfAPeriodicSignalAtAnyPeriodToSampleRatio) {
  const double Ts = 1.8e-4, T = 0.1;
  const Eigen::Index n = Eigen::Index(0.35 / Ts);  // 3.5 periods: three whole ones are used
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = double(k) * Ts;
    y(k) = 2.0 + 3.0 * std::sin(2 * kPi * 10 * t + 0.4) + 0.5 * std::cos(2 * kPi * 70 * t) + 0.2 * std::sin(2 * kPi * 900 * t);
  }
  const PeriodicPart p = periodic_part(y, Ts, T, 0, 250);
  EXPECT_EQ(p.periods, 3);
  EXPECT_EQ(p.harmonics(), 25);
  const double leak = 2e-4 * 0.2;
  EXPECT_NEAR(p.coefficients(0).real(), 2.0, leak);
  // 3 sin(θ + 0.4) = Re(c e^{iθ}) with c = 3 e^{i(0.4 − π/2)}
  EXPECT_NEAR(std::abs(p.coefficients(1)), 3.0, leak);
  EXPECT_NEAR(std::arg(p.coefficients(1)), 0.4 - kPi / 2, leak / 3);
  EXPECT_NEAR(std::abs(p.coefficients(7)), 0.5, leak);
  EXPECT_NEAR(std::arg(p.coefficients(7)), 0.0, leak / 0.5);
  EXPECT_LT(std::abs(p.coefficients(3)), leak);
  // the 900 Hz line lies above the band: not part of it
  for (double t : {0.0123, 0.2, 0.33})
    EXPECT_NEAR(p.value(t), 2.0 + 3.0 * std::sin(2 * kPi * 10 * t + 0.4) + 0.5 * std::cos(2 * kPi * 70 * t), 4e-3 * 0.2) << t;
  EXPECT_EQ(excited_lines(p), (std::vector<int>{1, 7}));
}

// White noise of σ on every sample: the real and imaginary parts of each period's coefficient
// at a line scatter with σ √(2/N) (N samples a period), so the standard error of the average
// over P periods is σ √(2/(N P)); averaged over the 20 lines of one record the estimate is
// within 15 % of it.
TEST(PeriodicPart, StandardErrorsAreThePeriodToPeriodScatter) {
  const double Ts = 1e-3, T = 0.1, sigma = 0.3;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, sigma);
  Eigen::VectorXd y(2000);
  for (Eigen::Index k = 0; k < y.size(); ++k) y(k) = std::sin(2 * kPi * 30 * double(k) * Ts) + g(rng);
  const PeriodicPart p = periodic_part(y, Ts, T, 0, 200);
  ASSERT_EQ(p.periods, 20);
  const double expected = sigma * std::sqrt(2.0 / (100 * 20));
  double mean_se = 0;
  for (int n = 1; n <= 20; ++n) mean_se += p.standard_errors(n) / 20;
  EXPECT_NEAR(mean_se / expected, 1.0, 0.15);
  EXPECT_NEAR(std::abs(p.coefficients(3)), 1.0, 5 * expected);
}

TEST(PeriodicPart, BadInputNamesTheField) {
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(50);
  EXPECT_THROW(periodic_part(y, 1e-3, 0.0, 0, 100, "train"), InputError);
  EXPECT_THROW(periodic_part(y, 1e-3, 0.1, 0, 100, "train"), InputError);  // 50 samples: no whole period of 100
  try {
    periodic_part(y, 1e-3, 0.01, 0, 400, "train");  // 10 samples a period cannot hold 4 harmonics
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("train.band_Hz"), std::string::npos) << e.what();
  }
}

// 72 µs (the committed histories) to 100 µs, a ratio of 1.389: the 1 kHz shedding keeps its
// amplitude to 0.5 % and its phase, a 60 Hz line to 1e-4.
TEST(TrainingSet, ResamplingToAnyLongerSampleTimeKeepsAmplitudeAndPhase) {
  const double dt = 72e-6, Ts = 1e-4;
  const int n = 6000;
  TrainingRun raw{"r", "h", Eigen::MatrixXd(n, 1), Eigen::MatrixXd(n, 1)};
  for (int k = 0; k < n; ++k) {
    raw.u(k, 0) = std::sin(2 * kPi * 60 * k * dt);
    raw.y(k, 0) = std::cos(2 * kPi * 1000 * k * dt);
  }
  const TrainingRun r = resample(raw, dt, Ts);
  ASSERT_EQ(r.samples(), Eigen::Index(std::floor((n - 1) * dt / Ts)) + 1);
  for (Eigen::Index k = 100; k < r.samples() - 100; ++k) {
    const double t = double(k) * Ts;
    ASSERT_NEAR(r.u(k, 0), std::sin(2 * kPi * 60 * t), 1e-4) << k;
    ASSERT_NEAR(r.y(k, 0), std::cos(2 * kPi * 1000 * t), 5e-3) << k;
  }
  EXPECT_THROW(resample(raw, dt, 5e-5), InputError);  // no upsampling
  // a whole multiple is the decimation
  const TrainingRun d = resample(raw, dt, 3 * dt);
  EXPECT_EQ(d.samples(), decimate(raw, dt, 3 * dt).samples());
}

rom::SurrogateModel dimensionless_model() {
  rom::SurrogateModel m;
  m.description = "test";
  m.form = rom::SurrogateForm::kDimensionless;
  m.reduced_sample_time = 0.25;
  m.reference_length_m = 0.05;
  m.inputs = {{"gap", "m", 0.0, 0.01}, {"rate", "m/s", 0.0, 0.002}};
  rom::OutputModel o;
  o.name = "lift";
  o.unit = "N/m";
  o.mean = 0.4;
  o.scale = 0.8;
  o.model = rom::ArxModel(rom::ArxOrders{1, {1, 1}, {0, 0}}, Eigen::VectorXd::Constant(1, 0.5),
                          {Eigen::VectorXd::Constant(1, 0.3), Eigen::VectorXd::Constant(1, -0.2)});
  o.noise = rom::ArNoise(Eigen::VectorXd::Constant(1, 0.6), 0.64);  // σ = 0.8/√(1 − 0.36) = 1
  o.by_speed = {{50.0, 0.5, 2.0}, {100.0, 0.3, 1.0}};
  m.outputs.push_back(o);
  return m;
}

// Ts = 0.25 D/U, inputs over D and U, outputs over qD, and the mean and noise σ of the
// training speeds interpolated linearly in U (held outside them).
TEST(SurrogateForm, AtSpeedMakesThePhysicalModelOfOneSpeed) {
  const rom::SurrogateModel m = dimensionless_model();
  const rom::SurrogateModel p = rom::at_speed(m, 75.0, 1.2);
  const double qD = 0.5 * 1.2 * 75 * 75 * 0.05;
  EXPECT_EQ(p.form, rom::SurrogateForm::kPhysical);
  EXPECT_DOUBLE_EQ(p.sample_time_s, 0.25 * 0.05 / 75);
  EXPECT_DOUBLE_EQ(p.inputs[0].scale, 0.01 * 0.05);
  EXPECT_DOUBLE_EQ(p.inputs[1].scale, 0.002 * 75);
  EXPECT_NEAR(p.outputs[0].mean, 0.4 * qD, 1e-12);  // halfway between 0.5 and 0.3
  EXPECT_NEAR(p.outputs[0].scale, 0.8 * qD, 1e-12);
  EXPECT_NEAR(p.outputs[0].noise.sigma(), 1.5, 1e-12);
  EXPECT_EQ(p.outputs[0].noise.coefficients(), m.outputs[0].noise.coefficients());
  EXPECT_TRUE(p.outputs[0].by_speed.empty());
  EXPECT_NEAR(rom::at_speed(m, 200.0, 1.2).outputs[0].noise.sigma(), 1.0, 1e-12);  // the last point held
  EXPECT_THROW(rom::at_speed(m, 0.0, 1.2), InputError);
  // a physical model is what it is; a dimensionless one cannot load a pcs without a speed
  EXPECT_EQ(rom::at_speed(p, 10.0, 1.0).sample_time_s, p.sample_time_s);
}

// A known physical model checked against its own noise-free simulation on a periodic input:
// fit 100 % of the periodic part, gain ratios 1 and phase errors 0 at the excited lines.
TEST(SurrogateCheck, AModelAgainstItsOwnPeriodicResponseFitsAndMatchesAtTheLines) {
  const rom::SurrogateModel model = rom::at_speed(dimensionless_model(), 100.0, 1.2);
  const double Ts = model.sample_time_s, T = 800 * Ts;
  const Eigen::Index n = 4 * 800;
  TrainingRun run{"periodic", "h", Eigen::MatrixXd(n, 2), Eigen::MatrixXd(n, 1)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = double(k) * Ts;
    run.u(k, 0) = 1e-3 * (std::sin(2 * kPi * t / T) + std::sin(2 * kPi * 5 * t / T + 1));
    run.u(k, 1) = 0.05 * std::sin(2 * kPi * 3 * t / T + 2);
  }
  // the model's own free run from rest (its periodic steady state after the first period)
  const rom::OutputModel& o = model.outputs[0];
  Eigen::MatrixXd un(n, 2);
  for (int j = 0; j < 2; ++j) un.col(j) = (run.u.col(j).array() - model.inputs[std::size_t(j)].offset) / model.inputs[std::size_t(j)].scale;
  run.y.col(0) = (o.mean + o.scale * o.model.simulate(un, Eigen::VectorXd::Zero(n)).array()).matrix();
  const TrainingRun steady{"periodic", "h", run.u.bottomRows(3 * 800), run.y.bottomRows(3 * 800)};
  CheckSettings s;
  s.period_s = T;
  s.band_Hz = 6 / T;
  const rom::ValidationRecord v = check_output(steady, model, 0, s);
  EXPECT_GT(v.fit_percent, 99.9);
  ASSERT_EQ(v.frequency.size(), 3u);  // lines 1 and 5 of the gap, 3 of the rate
  for (const auto& c : v.frequency) {
    EXPECT_NEAR(c.gain_ratio, 1.0, 1e-6) << c.frequency_Hz;
    EXPECT_NEAR(c.phase_error_rad, 0.0, 1e-6) << c.frequency_Hz;
  }
  EXPECT_NEAR(v.measured_mean, o.mean, 1e-3 * std::abs(o.mean));  // the record past the lags is not whole periods
}

}  // namespace
}  // namespace panto::fit
