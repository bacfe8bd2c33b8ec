#include "fit/order_selection.h"

#include "core/error.h"
#include "fit/arx_ls.h"
#include "fit/validation.h"

namespace panto::fit {

OrderSelection select_orders(const TrainingSet& train, const TrainingSet* validation, int output, const OrderGrid& grid,
                             OrderCriterion criterion, bool with_constant) {
  if (criterion == OrderCriterion::kValidationFit && (!validation || validation->runs().empty()))
    throw InputError("fit.order_criterion", "validation_fit", "needs a validation set with at least one run");
  if (grid.delay.size() != train.inputs().size())
    throw InputError("fit.order_grid.delay", std::to_string(grid.delay.size()) + " values",
                     "expected one per input (" + std::to_string(train.inputs().size()) + ")");
  OrderSelection sel;
  double best_score = 0;
  for (int na : grid.na)
    for (int nb : grid.nb) {
      OrderCandidate c;
      c.orders = rom::ArxOrders{na, std::vector<int>(train.inputs().size(), nb), grid.delay};
      const ArxLsResult ls = fit_arx_ls(train, output, c.orders, with_constant);
      c.aic = ls.aic;
      c.stable = ls.model.is_stable(1.0 - grid.max_pole_radius);
      if (validation && c.stable) {
        std::vector<double> y, yhat;
        const int n0 = c.orders.first_free_sample();
        for (const auto& run : validation->runs()) {
          const Eigen::VectorXd sim = ls.model.simulate(run.u, run.y.col(output));
          for (Eigen::Index k = n0; k < run.samples(); ++k) {
            y.push_back(run.y(k, output));
            yhat.push_back(sim(k));
          }
        }
        c.validation_fit_percent = fit_percent(Eigen::Map<Eigen::VectorXd>(y.data(), Eigen::Index(y.size())),
                                               Eigen::Map<Eigen::VectorXd>(yhat.data(), Eigen::Index(yhat.size())));
      }
      if (c.stable) {
        const double score = criterion == OrderCriterion::kAic ? -c.aic : c.validation_fit_percent;
        if (sel.best < 0 || score > best_score) {
          sel.best = int(sel.candidates.size());
          best_score = score;
        }
      }
      sel.candidates.push_back(c);
    }
  return sel;
}

}  // namespace panto::fit
