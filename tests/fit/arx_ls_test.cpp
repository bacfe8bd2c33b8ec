#include "fit/arx_ls.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {

using testing::Disturbance;

// Noise-free data: the regression is exact, so least squares returns the system to round-off.
TEST(ArxLs, RecoversANoiseFreeSystemExactly) {
  const TrainingSet set = testing::make_set(500, 1, Disturbance::kEquationWhite, 0.0);
  const ArxLsResult r = fit_arx_ls(set, 0, testing::true_orders());
  EXPECT_LT((r.model.parameters(false) - testing::true_system().parameters(false)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.rows, 500 - 2);  // the first two samples lack a lag
}

// With white equation error least squares is consistent and σ̂²(ΦᵀΦ)⁻¹ is its covariance
// (Ljung 1999, §9.2): over 8 seeds every estimate is within 3.5 standard errors and the
// normalised errors z = (θ̂ − θ)/SE have an RMS near 1 (40 values: the RMS of 40 standard
// normal z has a spread of ±0.11; [0.6, 1.5] is more than three of it).
TEST(ArxLs, EquationErrorEstimatesAndStandardErrorsAreRightUnderWhiteNoise) {
  const Eigen::VectorXd truth = testing::true_system().parameters(false);
  double sum_z2 = 0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const TrainingSet set = testing::make_set(4000, seed, Disturbance::kEquationWhite, 0.5);
    const ArxLsResult r = fit_arx_ls(set, 0, testing::true_orders());
    EXPECT_NEAR(r.residual_variance, 0.25, 0.25 * 0.1);  // σ_e² = 0.25; relative SE √(2/4000) = 2.2 %
    const Eigen::VectorXd z = (r.model.parameters(false) - truth).cwiseQuotient(r.standard_errors);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      EXPECT_LT(std::abs(z(i)), 3.5) << "seed " << seed << " parameter " << i;
      sum_z2 += z(i) * z(i);
      ++count;
    }
  }
  const double rms = std::sqrt(sum_z2 / count);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.5);
}

// Lags never cross a run boundary: two runs give (N1 − 2) + (N2 − 2) rows, and the first row
// of the second run holds only that run's samples.
TEST(ArxLs, RegressionRowsStayInsideTheirRun) {
  const TrainingSet set = testing::make_set(300, 3, Disturbance::kEquationWhite, 0.1, 2);
  Eigen::MatrixXd phi;
  Eigen::VectorXd y;
  arx_regression(set, 0, testing::true_orders(), true, phi, y);
  ASSERT_EQ(phi.rows(), 2 * 298);
  ASSERT_EQ(phi.cols(), 6);
  const TrainingRun& second = set.runs()[1];
  EXPECT_EQ(y(298), second.y(2, 0));
  EXPECT_EQ(phi(298, 0), second.y(1, 0));     // y_{k−1}
  EXPECT_EQ(phi(298, 1), second.y(0, 0));     // y_{k−2}
  EXPECT_EQ(phi(298, 2), second.u(1, 0));     // u_{1,k−1}
  EXPECT_EQ(phi(298, 3), second.u(0, 0));     // u_{1,k−2}
  EXPECT_EQ(phi(298, 4), second.u(2, 1));     // u_{2,k}
  EXPECT_EQ(phi(298, 5), 1.0);
}

TEST(ArxLs, OrdersThatDoNotFitAreInputErrors) {
  const TrainingSet set = testing::make_set(50, 1, Disturbance::kEquationWhite, 0.1);
  EXPECT_THROW(fit_arx_ls(set, 0, rom::ArxOrders{2, {2}, {1}}), InputError);          // one input of two
  EXPECT_THROW(fit_arx_ls(set, 0, rom::ArxOrders{30, {20, 20}, {0, 0}}), InputError);  // 70 parameters, 30 rows
  TrainingSet flat(1e-3, {{"heave", "m"}, {"velocity", "m/s"}}, {{"lift", "N/m"}});
  TrainingRun r = testing::make_run("flat", 200, 2, Disturbance::kEquationWhite, 0.1);
  r.u.col(1).setZero();  // the second input never moves
  flat.add_run(r);
  EXPECT_THROW(fit_arx_ls(flat, 0, testing::true_orders()), InputError);
}

}  // namespace
}  // namespace panto::fit
