// The output-error (simulation-error) refinement of an ARX model with Ceres: θ minimising
//   Σ_windows Σ_k ρ( y_k − ŷ_k(θ) ),
// ŷ the model's free run over each window, started from the measured outputs just before the
// window's warm-up (a short multiple-shooting: whole-run simulation error is too rugged a cost
// for lightly damped models, and a window bounds the effect of a wrong start). The first
// `warmup` samples of a window are simulated but not counted, so the measured (noisy) initial
// outputs have decayed to 1 % before a residual counts; the counted parts tile each run.
// Ljung 1999, §4.2 and §7.3 (the output-error model); Ceres Solver (Agarwal, Mierle et al.),
// Levenberg–Marquardt with automatic differentiation (DynamicAutoDiffCostFunction).
//
// Stability by construction: the denominator is parameterised by reflection coefficients
// κ_m = tanh ρ_m (ρ free), A from the Levinson step-up (rom/reflection.h), so every iterate has
// its poles strictly inside the unit circle (Schur–Cohn). A start with |κ| ≥ 1 (an unstable
// least-squares start) is clamped to `max_start_reflection`. With max_pole_radius R < 1 the
// denominator is that of the reflection coefficients with z scaled by R (a_i = R^i a'_i): every
// pole inside |z| < R.
//
// Robust loss per sample: Huber, ρ(r) = r² for |r| ≤ δ, 2δ|r| − δ² beyond; Cauchy,
// ρ(r) = δ² ln(1 + r²/δ²) (Ceres' HuberLoss/CauchyLoss conventions, δ = loss_scale). Ceres
// applies a loss to a whole residual block — here a window — so the fit returns each residual
// as ψ(r) = sign(r) √ρ(r) instead, which makes Σ ψ² the robust cost sample by sample.
// δ = 0 sets it from the start's own simulation residuals: 1.345 σ̂ (Huber) or 2.385 σ̂ (Cauchy),
// σ̂ = 1.4826 MAD, the 95 %-efficiency choices (Holland & Welsch 1977).
//
// Standard errors: `covariance` is Ceres' (JᵀJ)⁻¹ (ceres::Covariance, dense SVD) times
// σ̂² = Σψ²/(N − P), mapped from ρ to a by the step-up's Jacobian. It assumes white residuals;
// the residual of a body's lift is coloured (shedding), which makes these standard errors
// optimistic, often by a factor of 2 or more. `sandwich_covariance` is the window-cluster
// sandwich H⁻¹ (Σ_w g_w g_wᵀ) H⁻¹ · G/(G − 1) (H = JᵀJ, g_w = J_wᵀ ψ_w, G windows; White 1980,
// Liang & Zeger 1986): it holds for residuals correlated within a window and independent
// across windows (window ≫ correlation time), and needs tens of windows to be reliable.
#pragma once

#include <Eigen/Dense>

#include "fit/training_set.h"
#include "rom/arx_model.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

enum class RobustLoss { kL2, kHuber, kCauchy };
/// "l2", "huber", "cauchy".
const char* loss_name(RobustLoss loss);

struct OeSettings {
  int window_samples = 0;   ///< counted samples per window; 0: max(256, 4 × warm-up)
  int warmup_samples = -1;  ///< −1: the start's slowest pole decays to 1 % (at most 2000)
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0;    ///< δ in model output units; 0: from the start (see above)
  int max_iterations = 100;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  double max_start_reflection = 0.99;  ///< |κ| of the start are clamped to this
  /// Every pole inside |z| < max_pole_radius (1: stability alone). A bound below 1 keeps the
  /// model from near-integrators that a long, noisy record can favour: the time constant
  /// −Ts / ln R bounds its memory.
  double max_pole_radius = 1;
  bool covariance = true;   ///< compute ceres::Covariance
  bool sandwich = true;     ///< and the window-cluster sandwich
  int threads = 1;
};

struct OeResult {
  rom::ArxModel model;
  bool with_constant = false;
  rom::SolverRecord summary;        ///< the essentials of ceres::Solver::Summary, loss, δ
  Eigen::MatrixXd covariance;       ///< θ order of ArxModel::parameters; empty if not computed
  Eigen::VectorXd standard_errors;
  bool covariance_ok = false;       ///< ceres::Covariance::Compute succeeded
  Eigen::MatrixXd sandwich_covariance;
  Eigen::VectorXd sandwich_standard_errors;
  double residual_rms = 0;          ///< √(mean r²) of the plain simulation residuals at the end
  Eigen::Index residuals = 0;       ///< counted samples
  int windows = 0;
  int window_samples = 0, warmup_samples = 0;  ///< as used
  bool start_clamped = false;       ///< the start had a |κ| above max_start_reflection
  double covariance_time_s = 0;
};

/// Refines `start` (e.g. fit_arx_ls's model; its orders are kept) on output `output` of `set`
/// (normalised data). The solver's outcome is data: a failed or unconverged solve is reported
/// in `summary`, not thrown. InputError for a start with another input count or a set too short
/// for one window.
OeResult fit_arx_oe(const TrainingSet& set, int output, const rom::ArxModel& start, bool with_constant,
                    const OeSettings& settings = {});

}  // namespace panto::fit
