#include "fit/order_selection.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {

using testing::Disturbance;

// The known system (na = 2, nb = [2, 1]) with white equation error: on the grid na ∈ {1, 2, 3},
// nb ∈ {1, 2, 3} (nb the same for both inputs) the smallest structure that holds it is na = 2,
// nb = 2, and both criteria choose it; na = 1 cannot hold a resonance and loses by far.
TEST(OrderSelection, AicAndValidationFitFindTheTrueStructure) {
  const TrainingSet train = testing::make_set(5000, 21, Disturbance::kEquationWhite, 0.5);
  const TrainingSet valid = testing::make_set(3000, 22, Disturbance::kEquationWhite, 0.5);
  const OrderGrid grid{{1, 2, 3}, {1, 2, 3}, {1, 0}};
  const OrderSelection aic = select_orders(train, &valid, 0, grid, OrderCriterion::kAic);
  ASSERT_EQ(aic.candidates.size(), 9u);
  ASSERT_GE(aic.best, 0);
  EXPECT_EQ(aic.candidates[std::size_t(aic.best)].orders.na, 2);
  EXPECT_EQ(aic.candidates[std::size_t(aic.best)].orders.nb, (std::vector<int>{2, 2}));
  EXPECT_GT(aic.candidates[0].aic - aic.candidates[std::size_t(aic.best)].aic, 100.0);
  const OrderSelection fit = select_orders(train, &valid, 0, grid, OrderCriterion::kValidationFit);
  EXPECT_EQ(fit.candidates[std::size_t(fit.best)].orders.na, 2);
  EXPECT_EQ(fit.candidates[std::size_t(fit.best)].orders.nb, (std::vector<int>{2, 2}));
  EXPECT_GT(fit.candidates[std::size_t(fit.best)].validation_fit_percent, 50.0);
  EXPECT_THROW(select_orders(train, nullptr, 0, grid, OrderCriterion::kValidationFit), InputError);
  EXPECT_THROW(select_orders(train, nullptr, 0, OrderGrid{{2}, {2}, {1}}, OrderCriterion::kAic), InputError);
}

}  // namespace
}  // namespace panto::fit
