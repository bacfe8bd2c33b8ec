#include "pcs/newmark.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pcs/pantograph.h"

namespace panto::pcs {
namespace {

// Free vibration of m x'' + c x' + k x = 0 from x0, v0 (underdamped closed form).
double analytic_x(double m, double c, double k, double x0, double v0, double t) {
  const double wn = std::sqrt(k / m), z = c / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - z * z);
  return std::exp(-z * wn * t) * (x0 * std::cos(wd * t) + (v0 + z * wn * x0) / wd * std::sin(wd * t));
}

double error_at_1s(double dt) {
  const double m = 2, c = 4, k = 800;  // f_n = 3.18 Hz, ζ = 0.05
  Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
  M << m;
  C << c;
  K << k;
  NewmarkContact nm(M, C, K, dt, {}, -1);
  Eigen::VectorXd q(1), v(1), f = Eigen::VectorXd::Zero(1);
  q << 0.01;
  v << 0.2;
  nm.initialise(q, v, f, 0, 0);
  const int n = int(std::lround(1.0 / dt));
  for (int i = 0; i < n; ++i) nm.step(f, 0, 0);
  return std::abs(nm.q()(0) - analytic_x(m, c, k, 0.01, 0.2, 1.0));
}

TEST(Newmark, SingleDofMatchesAnalyticWithOrderTwo) {
  const double e1 = error_at_1s(2e-3), e2 = error_at_1s(1e-3), e3 = error_at_1s(5e-4);
  EXPECT_LT(e3, 1e-5);  // amplitude 0.014 m: 0.1 % at Δt = 5e-4 s
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  EXPECT_GT(p1, 1.9) << e1 << " " << e2;
  EXPECT_GT(p2, 1.9) << e2 << " " << e3;
  EXPECT_LT(p2, 2.1);
}

TEST(Newmark, UndampedChainConservesEnergyToRoundOff) {
  LumpedPantograph p = LumpedPantograph::li2025_table1();
  p.damping_Ns_per_m = {0, 0, 0, 0};
  NewmarkContact nm(p.mass_matrix(), p.damping_matrix(), p.stiffness_matrix(), 1e-4, {}, -1);
  Eigen::VectorXd q(4), v = Eigen::VectorXd::Zero(4), f = Eigen::VectorXd::Zero(4);
  q << 0.01, 0.02, -0.01, 0.03;
  nm.initialise(q, v, f, 0, 0);
  const double e0 = nm.energy();
  for (int i = 0; i < 20000; ++i) nm.step(f, 0, 0);
  // The average-acceleration rule conserves ½vᵀMv + ½qᵀKq of a linear undamped system exactly.
  EXPECT_NEAR(nm.energy() / e0, 1.0, 1e-11);
}

TEST(Newmark, DampingDissipates) {
  const LumpedPantograph p = LumpedPantograph::li2025_table1();
  NewmarkContact nm(p.mass_matrix(), p.damping_matrix(), p.stiffness_matrix(), 1e-4, {}, -1);
  Eigen::VectorXd q(4), v = Eigen::VectorXd::Zero(4), f = Eigen::VectorXd::Zero(4);
  q << 0.01, 0.02, -0.01, 0.03;
  nm.initialise(q, v, f, 0, 0);
  double last = nm.energy();
  for (int i = 0; i < 2000; ++i) {
    nm.step(f, 0, 0);
    ASSERT_LE(nm.energy(), last * (1 + 1e-12));
    last = nm.energy();
  }
}

}  // namespace
}  // namespace panto::pcs
