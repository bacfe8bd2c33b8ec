#include "pcs/pantograph.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"

namespace panto::pcs {
namespace {

// Two masses on a chain (EN 50318: frame m1 = 15 kg on k1 = 50 N/m, head m2 = 7.2 kg on
// k2 = 4200 N/m), the head also on a spring kc to the ground: det(K − λM) = 0 is
// m1 m2 λ² − (m1 (k2 + kc) + m2 (k1 + k2)) λ + (k1 + k2)(k2 + kc) − k2² = 0.
void expect_two_mass_roots(double kc) {
  const LumpedPantograph p = LumpedPantograph::en50318();
  const double m1 = 15, m2 = 7.2, k1 = 50, k2 = 4200;
  const double a = m1 * m2, b = -(m1 * (k2 + kc) + m2 * (k1 + k2)), c = (k1 + k2) * (k2 + kc) - k2 * k2;
  const double d = std::sqrt(b * b - 4 * a * c);
  const double f_lo = std::sqrt((-b - d) / (2 * a)) / (2 * kPi), f_hi = std::sqrt((-b + d) / (2 * a)) / (2 * kPi);
  const LumpedPantograph::Modes m = p.modes(kc);
  ASSERT_EQ(m.frequency_Hz.size(), 2u);
  EXPECT_NEAR(m.frequency_Hz[0], f_lo, 1e-10 * f_hi);
  EXPECT_NEAR(m.frequency_Hz[1], f_hi, 1e-10 * f_hi);
  // Each shape solves (K + kc e eᵀ − ω² M) φ = 0 and has its largest component +1.
  Eigen::MatrixXd K = p.stiffness_matrix();
  K(1, 1) += kc;
  for (int i = 0; i < 2; ++i) {
    const double w2 = std::pow(2 * kPi * m.frequency_Hz[std::size_t(i)], 2);
    const Eigen::VectorXd phi = m.shapes.col(i);
    EXPECT_LT((K * phi - w2 * p.mass_matrix() * phi).norm(), 1e-9 * K.norm());
    EXPECT_DOUBLE_EQ(phi.cwiseAbs().maxCoeff(), 1.0);
    EXPECT_DOUBLE_EQ(phi.maxCoeff(), 1.0);
  }
}

TEST(LumpedPantograph, FreeModesOfTheTwoMassModel) { expect_two_mass_roots(0); }
TEST(LumpedPantograph, ModesOnTheWire) { expect_two_mass_roots(3462.6); }

TEST(LumpedPantograph, FreeModesAgreeWithNaturalFrequencies) {
  const LumpedPantograph p = LumpedPantograph::li2025_table1();
  const auto f = p.natural_frequencies_Hz();
  const auto m = p.modes();
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(m.frequency_Hz[i], f[i], 1e-12 * f.back());
}

}  // namespace
}  // namespace panto::pcs
