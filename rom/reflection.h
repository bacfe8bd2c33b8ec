// Reflection (partial-correlation) coefficients of a monic polynomial A(z) = 1 + Σ α_i z^{-i},
// the Levinson–Durbin step-up recursion and its inverse (Schur–Cohn step-down):
//   α^{(m)}_i = α^{(m-1)}_i + κ_m α^{(m-1)}_{m-i}  (i < m),   α^{(m)}_m = κ_m.
// A has all its zeros strictly inside the unit circle if and only if every |κ_m| < 1
// (Schur–Cohn; Kay, "Modern Spectral Estimation", 1988, §6.3). Both the AR residual (Burg's
// estimates are reflection coefficients) and the output-error fit (κ = tanh ρ with ρ free)
// use this to keep their denominators stable by construction.
//
// Sign convention: an autoregression y_k = Σ a_i y_{k-i} + … has A(z) = 1 − Σ a_i z^{-i}, so
// α_i = −a_i. The template accepts ceres::Jet so that the fit differentiates through it.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

/// α_1..α_p from κ_1..κ_p (step-up). `alpha` and `kappa` hold p values each.
template <class T>
void polynomial_from_reflection(const T* kappa, int p, T* alpha) {
  std::vector<T> previous(std::size_t(p > 0 ? p : 0));
  for (int m = 1; m <= p; ++m) {
    for (int i = 0; i < m - 1; ++i) previous[std::size_t(i)] = alpha[i];
    const T& k = kappa[m - 1];
    for (int i = 1; i < m; ++i) alpha[i - 1] = previous[std::size_t(i - 1)] + k * previous[std::size_t(m - i - 1)];
    alpha[m - 1] = k;
  }
}

/// κ_1..κ_p from α_1..α_p (step-down). A κ with |κ| ≥ 1 means A has a zero on or outside the
/// unit circle; the recursion then stops and the remaining κ are returned as 1 (a "not
/// minimum-phase" marker, never a value to use).
inline Eigen::VectorXd reflection_from_polynomial(const Eigen::VectorXd& alpha) {
  const int p = int(alpha.size());
  Eigen::VectorXd kappa = Eigen::VectorXd::Ones(p);
  Eigen::VectorXd current = alpha;
  for (int m = p; m >= 1; --m) {
    const double k = current(m - 1);
    kappa(m - 1) = k;
    if (!(std::abs(k) < 1.0)) return kappa;
    Eigen::VectorXd lower(m - 1);
    for (int i = 1; i < m; ++i) lower(i - 1) = (current(i - 1) - k * current(m - i - 1)) / (1.0 - k * k);
    current = lower;
  }
  return kappa;
}

/// The polynomials of every order 1..p on the way up (row m−1 holds α^{(m)}_1..α^{(m)}_m): the
/// successive best linear predictors of a stationary process, used to start one exactly in
/// its stationary distribution.
inline std::vector<Eigen::VectorXd> predictor_ladder(const Eigen::VectorXd& kappa) {
  std::vector<Eigen::VectorXd> ladder;
  for (int m = 1; m <= kappa.size(); ++m) {
    Eigen::VectorXd alpha(m);
    polynomial_from_reflection(kappa.data(), m, alpha.data());
    ladder.push_back(alpha);
  }
  return ladder;
}

}  // namespace panto::rom
