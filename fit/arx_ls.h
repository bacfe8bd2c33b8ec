// The equation-error (ARX) fit: θ minimising Σ_k (y_k − φ_kᵀ θ)² with the regressor
//   φ_k = [y_{k−1} … y_{k−na}, u_{j,k−d_j} … u_{j,k−d_j−nb_j+1} (each input j), 1 (with a constant)]
// built from measured outputs: linear least squares (Householder QR, Eigen). Ljung 1999, §7.3.
//
// Consistent when the disturbance enters as white noise in the equation (A(q) y = B(q) u + e).
// Coloured or output-added noise (y = B/A u + v, as the shedding residual of a body's lift)
// makes the regressors y_{k−i} correlate with the error and biases the a_i (and with them
// the poles) — the reason fit/arx_oe.h refines this estimate by simulation error; used here as
// its start and for fast order scans. The covariance σ̂² (ΦᵀΦ)⁻¹ is the textbook one and is
// right only for white equation errors.
#pragma once

#include <Eigen/Dense>

#include "fit/training_set.h"
#include "rom/arx_model.h"

namespace panto::fit {

struct ArxLsResult {
  rom::ArxModel model;
  bool with_constant = false;
  Eigen::MatrixXd covariance;       ///< σ̂² (ΦᵀΦ)⁻¹, θ order of ArxModel::parameters
  Eigen::VectorXd standard_errors;  ///< √diag(covariance)
  double residual_variance = 0;     ///< σ̂² = RSS/(N − P)
  Eigen::Index rows = 0;            ///< N: the samples with every lag inside its run
  double aic = 0;                   ///< N ln(RSS/N) + 2P (Akaike 1974)
};

/// Fits output `output` of `set` (use normalised data: fit/training_set.h). InputError naming
/// fit.orders for orders that do not fit the set (another input count, more parameters than
/// rows).
ArxLsResult fit_arx_ls(const TrainingSet& set, int output, const rom::ArxOrders& orders, bool with_constant = false);

/// The regression matrix Φ and target y of the fit (rows in run order, lags within runs).
void arx_regression(const TrainingSet& set, int output, const rom::ArxOrders& orders, bool with_constant,
                    Eigen::MatrixXd& phi, Eigen::VectorXd& target);

}  // namespace panto::fit
