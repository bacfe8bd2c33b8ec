// Order selection over a small grid of (na, nb) by equation-error fits (fit/arx_ls.h): either
// Akaike's information criterion on the training set, AIC = N ln(RSS/N) + 2P (Akaike 1974;
// Ljung 1999, §16.4), or the free-run fit % on a validation set (runs the fit has not seen),
// the criterion that matches the surrogate's use (simulation, not one-step prediction).
// Unstable candidates never win. AIC tends to pick orders a little too high on long records;
// validation error needs a validation set that excites what the training set does.
#pragma once

#include <limits>
#include <vector>

#include "fit/training_set.h"
#include "rom/arx_model.h"

namespace panto::fit {

enum class OrderCriterion { kAic, kValidationFit };

struct OrderGrid {
  std::vector<int> na;     ///< e.g. {1, 2, 3, 4}
  std::vector<int> nb;     ///< taps, the same for every input
  std::vector<int> delay;  ///< one per input, fixed over the grid
  double max_pole_radius = 1;  ///< candidates with a pole at or beyond it count as unstable
};

struct OrderCandidate {
  rom::ArxOrders orders;
  double aic = std::numeric_limits<double>::quiet_NaN();
  double validation_fit_percent = std::numeric_limits<double>::quiet_NaN();  ///< NaN without a set
  bool stable = false;
};

struct OrderSelection {
  std::vector<OrderCandidate> candidates;  ///< na-major
  int best = -1;                           ///< index into candidates; −1: no stable candidate
};

/// `validation` is required for kValidationFit (InputError otherwise).
OrderSelection select_orders(const TrainingSet& train, const TrainingSet* validation, int output, const OrderGrid& grid,
                             OrderCriterion criterion, bool with_constant = false);

}  // namespace panto::fit
