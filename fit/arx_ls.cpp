#include "fit/arx_ls.h"

#include <cmath>

#include "core/error.h"

namespace panto::fit {

void arx_regression(const TrainingSet& set, int output, const rom::ArxOrders& orders, bool with_constant,
                    Eigen::MatrixXd& phi, Eigen::VectorXd& target) {
  const int n0 = orders.first_free_sample(), P = orders.parameters(with_constant);
  Eigen::Index rows = 0;
  for (const auto& r : set.runs()) rows += std::max<Eigen::Index>(0, r.samples() - n0);
  phi.resize(rows, P);
  target.resize(rows);
  Eigen::Index row = 0;
  for (const auto& r : set.runs()) {
    for (Eigen::Index k = n0; k < r.samples(); ++k, ++row) {
      int c = 0;
      for (int i = 1; i <= orders.na; ++i) phi(row, c++) = r.y(k - i, output);
      for (int j = 0; j < orders.inputs(); ++j)
        for (int l = 0; l < orders.nb[std::size_t(j)]; ++l) phi(row, c++) = r.u(k - orders.delay[std::size_t(j)] - l, j);
      if (with_constant) phi(row, c++) = 1.0;
      target(row) = r.y(k, output);
    }
  }
}

ArxLsResult fit_arx_ls(const TrainingSet& set, int output, const rom::ArxOrders& orders, bool with_constant) {
  orders.check("fit.orders");
  PANTO_CHECK(output >= 0 && output < int(set.outputs().size()), "an output of the set");
  if (orders.inputs() != int(set.inputs().size()))
    throw InputError("fit.orders.nb", std::to_string(orders.inputs()) + " inputs",
                     "expected one per input of the training set (" + std::to_string(set.inputs().size()) + ")");
  Eigen::MatrixXd phi;
  Eigen::VectorXd y;
  arx_regression(set, output, orders, with_constant, phi, y);
  const Eigen::Index N = phi.rows(), P = phi.cols();
  if (N <= P)
    throw InputError("fit.orders", std::to_string(P) + " parameters",
                     "the training set gives only " + std::to_string(N) + " rows with every lag inside a run");
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(phi);
  if (qr.rank() < P)
    throw InputError("fit.orders", std::to_string(P) + " parameters",
                     "the regressors are linearly dependent (rank " + std::to_string(qr.rank()) +
                         "): an input without excitation, or orders too high for the data");
  const Eigen::VectorXd theta = qr.solve(y);
  const double rss = (y - phi * theta).squaredNorm();
  ArxLsResult r;
  r.model = rom::ArxModel::from_parameters(orders, theta, with_constant);
  r.with_constant = with_constant;
  r.rows = N;
  r.residual_variance = rss / double(N - P);
  const Eigen::MatrixXd information = phi.transpose() * phi;
  r.covariance = r.residual_variance * information.ldlt().solve(Eigen::MatrixXd::Identity(P, P));
  r.standard_errors = r.covariance.diagonal().cwiseSqrt();
  r.aic = double(N) * std::log(rss / double(N)) + 2.0 * double(P);
  return r;
}

}  // namespace panto::fit
