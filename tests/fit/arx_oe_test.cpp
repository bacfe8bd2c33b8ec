#include "fit/arx_oe.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "core/error.h"
#include "fit/arx_ls.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {

using testing::Disturbance;

OeSettings with_loss(RobustLoss loss) {
  OeSettings s;
  s.loss = loss;
  return s;
}

OeResult fit_from_ls(const TrainingSet& set, RobustLoss loss) {
  return fit_arx_oe(set, 0, fit_arx_ls(set, 0, testing::true_orders()).model, false, with_loss(loss));
}

// A known system under coloured output noise (AR(1), φ = 0.9, σ_v = 1; 5000 samples), over 8
// seeds: every output-error estimate lies within 3.5 window-sandwich standard errors of the
// truth, and the normalised errors have an RMS near 1 (40 values: ±0.11; [0.6, 1.5]). Ceres'
// own standard errors assume white residuals: for the poles they are optimistic (over 60
// seeds, measured while writing this test: 0.0020 and 0.0017 against a spread of 0.0027 for
// a1 and a2, where the sandwich gave 0.0027 and 0.0028).
TEST(ArxOe, RecoversAKnownSystemUnderColouredNoiseWithinThreeStandardErrors) {
  const Eigen::VectorXd truth = testing::true_system().parameters(false);
  double sum_z2 = 0, naive_a = 0, sandwich_a = 0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const TrainingSet set = testing::make_set(5000, seed, Disturbance::kOutputColoured, 1.0);
    const OeResult r = fit_from_ls(set, RobustLoss::kL2);
    ASSERT_TRUE(r.summary.usable) << r.summary.message;
    ASSERT_TRUE(r.covariance_ok);
    ASSERT_EQ(r.sandwich_standard_errors.size(), 5);
    const Eigen::VectorXd z = (r.model.parameters(false) - truth).cwiseQuotient(r.sandwich_standard_errors);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      EXPECT_LT(std::abs(z(i)), 3.5) << "seed " << seed << " parameter " << i;
      sum_z2 += z(i) * z(i);
      ++count;
    }
    naive_a += r.standard_errors(0) + r.standard_errors(1);
    sandwich_a += r.sandwich_standard_errors(0) + r.sandwich_standard_errors(1);
  }
  const double rms = std::sqrt(sum_z2 / count);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.5);
  EXPECT_LT(naive_a, 0.85 * sandwich_a);  // coloured residuals: the white-noise covariance is optimistic
}

// Under coloured output noise the equation-error fit is biased (its regressors y_{k−i} carry
// the noise): over 3 seeds of 20000 samples least squares misses a1 and a2 by ~0.027 and
// ~0.030 (about 20 of its standard errors; measured while writing the test), the output-error fit by less than a fifth of that.
TEST(ArxOe, OutputErrorRemovesTheEquationErrorBias) {
  const Eigen::VectorXd truth = testing::true_system().parameters(false);
  Eigen::Vector2d bias_ls = Eigen::Vector2d::Zero(), bias_oe = Eigen::Vector2d::Zero(), se_ls = Eigen::Vector2d::Zero();
  for (std::uint64_t seed = 11; seed <= 13; ++seed) {
    const TrainingSet set = testing::make_set(20000, seed, Disturbance::kOutputColoured, 1.0);
    const ArxLsResult ls = fit_arx_ls(set, 0, testing::true_orders());
    const OeResult oe = fit_arx_oe(set, 0, ls.model, false, with_loss(RobustLoss::kL2));
    bias_ls += (ls.model.a() - truth.head(2)) / 3;
    bias_oe += (oe.model.a() - truth.head(2)) / 3;
    se_ls += ls.standard_errors.head(2) / 3;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(std::abs(bias_ls(i)), 5 * se_ls(i)) << "a" << i + 1 << ": least squares should be biased here";
    EXPECT_LT(std::abs(bias_oe(i)), 0.2 * std::abs(bias_ls(i))) << "a" << i + 1;
  }
}

// Twenty spikes of ±200 σ_y in 5000 samples (a sensor glitch, a bad restart): plain L2 is
// dragged far off (tens of standard errors, measured), Huber and Cauchy stay within 3.5 of the
// clean fit's standard errors around the truth. The least-squares start is itself spoilt by
// the spikes; the robust losses recover from it.
TEST(ArxOe, RobustLossShrugsOffOutliers) {
  const Eigen::VectorXd truth = testing::true_system().parameters(false);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TrainingSet clean = testing::make_set(5000, seed, Disturbance::kOutputColoured, 1.0);
    const Eigen::VectorXd se = fit_from_ls(clean, RobustLoss::kL2).sandwich_standard_errors;
    TrainingRun run = clean.runs()[0];
    const double sy = std::sqrt((run.y.array() - run.y.mean()).square().mean());
    std::mt19937_64 engine(seed + 99);
    for (int i = 0; i < 20; ++i) run.y(10 + long(engine() % 4980), 0) += (engine() & 1 ? 1 : -1) * 200 * sy;
    TrainingSet dirty(clean.sample_time_s(), clean.inputs(), clean.outputs());
    dirty.add_run(run);
    const double l2 = (fit_from_ls(dirty, RobustLoss::kL2).model.parameters(false) - truth).cwiseQuotient(se).cwiseAbs().maxCoeff();
    EXPECT_GT(l2, 10.0) << "seed " << seed;
    for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
      const OeResult r = fit_from_ls(dirty, loss);
      const double z = (r.model.parameters(false) - truth).cwiseQuotient(se).cwiseAbs().maxCoeff();
      EXPECT_LT(z, 3.5) << loss_name(loss) << " seed " << seed;
      EXPECT_GT(r.summary.loss_scale, 0.0);
      EXPECT_EQ(r.summary.loss, loss_name(loss));
    }
    // A loss scale given by hand (1.345 σ_v, σ_v = 1 known here) does as well.
    OeSettings s = with_loss(RobustLoss::kHuber);
    s.loss_scale = 1.345;
    const OeResult r = fit_arx_oe(dirty, 0, fit_arx_ls(dirty, 0, testing::true_orders()).model, false, s);
    EXPECT_EQ(r.summary.loss_scale, 1.345);
    EXPECT_LT((r.model.parameters(false) - truth).cwiseQuotient(se).cwiseAbs().maxCoeff(), 3.5) << "seed " << seed;
  }
}

// An unstable start (poles of radius √1.2 ≈ 1.10) is clamped into the unit circle, every
// iterate is stable by the parameterisation, and the fit still finds the system.
TEST(ArxOe, PolesStayInsideTheUnitCircle) {
  const TrainingSet set = testing::make_set(5000, 4, Disturbance::kOutputColoured, 0.5);
  const rom::ArxModel bad(testing::true_orders(), Eigen::Vector2d(2.1, -1.2),
                          {Eigen::Vector2d(1.0, 0.5), Eigen::VectorXd::Constant(1, -0.8)});
  ASSERT_FALSE(bad.is_stable());
  const OeResult r = fit_arx_oe(set, 0, bad, false, with_loss(RobustLoss::kL2));
  EXPECT_TRUE(r.start_clamped);
  EXPECT_TRUE(r.model.is_stable());
  EXPECT_NEAR(r.model.a()(0), 1.5, 0.02);
  EXPECT_NEAR(r.model.a()(1), -0.7, 0.02);
}

// A bound on the pole radius: above the true poles' (√0.7 ≈ 0.837) the fit finds the system as
// before; below them the optimum lies on the bound, and no pole passes it.
TEST(ArxOe, PolesStayInsideTheMaximumRadius) {
  const TrainingSet set = testing::make_set(5000, 4, Disturbance::kOutputColoured, 0.5);
  const rom::ArxModel start = fit_arx_ls(set, 0, testing::true_orders()).model;
  OeSettings s = with_loss(RobustLoss::kL2);
  s.max_pole_radius = 0.9;
  const OeResult wide = fit_arx_oe(set, 0, start, false, s);
  EXPECT_NEAR(wide.model.a()(0), 1.5, 0.02);
  EXPECT_NEAR(wide.model.a()(1), -0.7, 0.02);
  s.max_pole_radius = 0.8;
  const OeResult tight = fit_arx_oe(set, 0, start, false, s);
  for (Eigen::Index i = 0; i < tight.model.poles().size(); ++i) EXPECT_LE(std::abs(tight.model.poles()(i)), 0.8 + 1e-12);
  EXPECT_TRUE(tight.summary.usable) << tight.summary.message;
  s.max_pole_radius = 1.5;
  EXPECT_THROW(fit_arx_oe(set, 0, start, false, s), InputError);
}

// The outcome is data: Ceres' essentials, the windows used, timings.
TEST(ArxOe, SummaryHoldsTheSolverEssentials) {
  const TrainingSet set = testing::make_set(3000, 5, Disturbance::kOutputColoured, 1.0, 2);
  const auto t0 = std::chrono::steady_clock::now();
  const OeResult r = fit_from_ls(set, RobustLoss::kHuber);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.summary.termination, "CONVERGENCE");
  EXPECT_FALSE(r.summary.message.empty());
  EXPECT_GT(r.summary.iterations, 0);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
  EXPECT_GE(r.summary.time_s, 0.0);
  EXPECT_LT(r.summary.time_s, wall + 1e-9);
  EXPECT_TRUE(r.summary.usable);
  // Warm-up: the slowest pole (radius √0.7) decays to 1 % in ⌈ln 0.01 / ln √0.7⌉ = 26 samples
  // (the start's poles are a little off, hence the range); windows tile both runs.
  EXPECT_GE(r.warmup_samples, 20);
  EXPECT_LE(r.warmup_samples, 30);
  EXPECT_EQ(r.residuals, 2 * (3000 - 2 - r.warmup_samples));
  EXPECT_GT(r.windows, 10);
  EXPECT_NEAR(r.residual_rms, 1.0, 0.1);  // σ_v = 1
  std::printf("[ timing ] OE fit of 2 × 3000 samples, 5 parameters: solver %.4f s, covariances %.4f s, %d iterations\n",
              r.summary.time_s, r.covariance_time_s, r.summary.iterations);
}

TEST(ArxOe, AStartOfAnotherShapeOrASetTooShortIsAnInputError) {
  const TrainingSet set = testing::make_set(100, 1, Disturbance::kOutputColoured, 1.0);
  EXPECT_THROW(fit_arx_oe(set, 0, rom::ArxModel(rom::ArxOrders{1, {1}, {0}}, Eigen::VectorXd::Constant(1, 0.5),
                                                {Eigen::VectorXd::Ones(1)}),
                          false),
               InputError);
  OeSettings s;
  s.warmup_samples = 200;
  EXPECT_THROW(fit_arx_oe(set, 0, testing::true_system(), false, s), InputError);
}

}  // namespace
}  // namespace panto::fit
