#include "hifi/flow/derived_fields.h"

#include <gtest/gtest.h>

#include <random>

namespace panto::hifi {
namespace {

// G(r, c) = ∂u_r/∂x_c; expected values by hand from ω = G(1,0) − G(0,1), Q = ½(|Ω|² − |S|²).
TEST(DerivedFields, RotationShearAndStrain) {
  const double Omega = 2.5, gamma = 4.0, eps = 1.5;
  Eigen::Matrix2d rotation, shear, strain;
  rotation << 0, -Omega, Omega, 0;  // u = (−Ω y, Ω x): |Ω|² = 2Ω², S = 0
  shear << 0, gamma, 0, 0;          // u = (γ y, 0): |Ω|² = |S|² = γ²/2
  strain << eps, 0, 0, -eps;        // u = (ε x, −ε y): Ω = 0, |S|² = 2ε²
  std::vector<double> w, Q;
  derived_fields({rotation, shear, strain}, w, Q);
  EXPECT_EQ(w, (std::vector<double>{2 * Omega, -gamma, 0}));
  EXPECT_EQ(Q, (std::vector<double>{Omega * Omega, 0, -eps * eps}));
}

TEST(DerivedFields, QIsTheDeterminantOfATraceFreeGradient) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-3, 3);
  std::vector<Eigen::Matrix2d> G(20);
  for (auto& g : G) {
    g << d(rng), d(rng), d(rng), 0;
    g(1, 1) = -g(0, 0);
  }
  std::vector<double> w, Q;
  derived_fields(G, w, Q);
  // |G| ≤ 3: round-off of sums of a few terms of size ≤ 9
  for (std::size_t c = 0; c < G.size(); ++c) EXPECT_NEAR(Q[c], G[c].determinant(), 1e-14);
}

}  // namespace
}  // namespace panto::hifi
