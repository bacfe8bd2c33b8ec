#include "rom/reflection.h"

#include <gtest/gtest.h>

#include <random>

#include "rom/arx_model.h"

namespace panto::rom {
namespace {

// Schur–Cohn: any reflection coefficients inside (−1, 1) give a polynomial with every zero
// inside the unit circle, and stepping down returns them (to round-off of the recursion).
TEST(Reflection, AnyCoefficientsInsideOneGiveAStablePolynomial) {
  std::mt19937_64 engine(2024);
  std::uniform_real_distribution<double> k(-0.999, 0.999);
  for (int p = 1; p <= 6; ++p)
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd kappa(p), alpha(p);
      for (int m = 0; m < p; ++m) kappa(m) = k(engine);
      polynomial_from_reflection(kappa.data(), p, alpha.data());
      const ArxModel model(ArxOrders{p, {}, {}}, -alpha, {});
      ASSERT_TRUE(model.is_stable()) << "p = " << p << " trial " << trial;
      EXPECT_LT((reflection_from_polynomial(alpha) - kappa).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_EQ(predictor_ladder(kappa).back(), alpha);
    }
}

// Order 2 by hand: α^{(2)} = (κ1 + κ1 κ2, κ2). A polynomial with a zero outside, here
// A(z) = 1 − 1.5 z⁻¹ + 0.4 z⁻², α = (−1.5, 0.4) (zeros 1.15 and 0.35), has |κ1| ≥ 1.
TEST(Reflection, StepUpByHandAndAnUnstablePolynomial) {
  const double kappa[2] = {0.5, -0.3};
  double alpha[2];
  polynomial_from_reflection(kappa, 2, alpha);
  EXPECT_DOUBLE_EQ(alpha[0], 0.5 + 0.5 * -0.3);
  EXPECT_DOUBLE_EQ(alpha[1], -0.3);
  const Eigen::VectorXd k = reflection_from_polynomial(Eigen::Vector2d(-1.5, 0.4));
  EXPECT_GE(k.cwiseAbs().maxCoeff(), 1.0);
}

}  // namespace
}  // namespace panto::rom
