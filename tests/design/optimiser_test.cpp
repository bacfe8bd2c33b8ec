#include "design/optimiser.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/case_keys.h"
#include "core/error.h"

namespace panto::design {
namespace {

// Rosenbrock's valley, f = (1 − x)² + 100 (y − x²)²: one minimum, f = 0 at (1, 1).
double rosenbrock(const std::vector<double>& x) {
  return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
}

Problem rosenbrock_problem(double x_upper = 2) {
  Problem p;
  p.variables = {{"x", -2, x_upper, -1.2}, {"y", -1, 3, 1}};
  p.evaluate = [](const std::vector<double>& x) { return Evaluation{rosenbrock(x), {}, {}, ""}; };
  return p;
}

OptimiserSettings tight() {
  OptimiserSettings s;
  s.global_maxeval = 200;
  s.local_maxeval = 3000;
  s.xtol = 1e-8;
  s.ftol_rel = 0;
  return s;
}

TEST(Optimiser, RosenbrockWithinBoundsReachesItsMinimum) {
  const OptimiserResult r = optimise(rosenbrock_problem(), tight());
  // xtol 1e-8 of the scaled box; the valley's floor is flat to O(Δ²), hence 1e-5 on x
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
  EXPECT_LT(r.objective, 1e-9);
  EXPECT_EQ(r.global.algorithm, "GN_DIRECT_L");
  EXPECT_EQ(r.local.algorithm, "LN_BOBYQA");
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.history.front().stage, "baseline");
  EXPECT_EQ(int(r.history.size()), 1 + r.global.evaluations + r.local.evaluations);
  EXPECT_LE(r.global.evaluations, 200 + 2);  // DIRECT-L may finish its last division
}

TEST(Optimiser, RosenbrockWithAnActiveBound) {
  // x ≤ 0.5: the minimum lies on the bound, y = x² = 0.25, f = (1 − 0.5)² = 0.25
  const OptimiserResult r = optimise(rosenbrock_problem(0.5), tight());
  EXPECT_NEAR(r.x[0], 0.5, 1e-7);
  EXPECT_NEAR(r.x[1], 0.25, 1e-5);
  EXPECT_NEAR(r.objective, 0.25, 1e-9);
}

// min (x − 2)² + (y − 1)² subject to x + y ≤ 2: the projection of (2, 1) onto the line,
// (1.5, 0.5), f = 0.5, the constraint active (its multiplier 1).
Problem constrained_quadratic() {
  Problem p;
  p.variables = {{"x", -5, 5, 0}, {"y", -5, 5, 0}};
  p.constraint_names = {"x+y<=2"};
  p.evaluate = [](const std::vector<double>& x) {
    return Evaluation{(x[0] - 2) * (x[0] - 2) + (x[1] - 1) * (x[1] - 1), {x[0] + x[1] - 2}, {}, ""};
  };
  return p;
}

TEST(Optimiser, ConstrainedQuadraticWithAnActiveInequality) {
  OptimiserSettings s = tight();
  s.constraint_tol = 1e-9;
  const OptimiserResult r = optimise(constrained_quadratic(), s);
  EXPECT_EQ(r.local.algorithm, "LN_COBYLA");
  EXPECT_NEAR(r.x[0], 1.5, 1e-5);  // COBYLA's linear models: 1e-8 xtol gives ~1e-6 here
  EXPECT_NEAR(r.x[1], 0.5, 1e-5);
  EXPECT_NEAR(r.objective, 0.5, 1e-5);
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.x[0] + r.x[1] - 2, 1e-9);
}

TEST(Optimiser, NaNAndFailedEvaluationsArePenalisedNotPassedOn) {
  Problem p = rosenbrock_problem();
  p.evaluate = [](const std::vector<double>& x) {
    if (x[0] > 1.6) return Evaluation{std::numeric_limits<double>::quiet_NaN(), {}, {}, ""};
    if (x[1] > 2.5) throw std::runtime_error("solver diverged");
    return Evaluation{rosenbrock(x), {}, {}, ""};
  };
  const OptimiserResult r = optimise(p, tight());
  int nan = 0, thrown = 0;
  for (const auto& e : r.history) {
    EXPECT_TRUE(std::isfinite(e.penalised)) << e.index;
    if (e.failure == "objective not finite") ++nan;
    if (e.failure == "solver diverged") ++thrown;
    if (!e.failure.empty()) {
      EXPECT_FALSE(e.feasible);
    }
  }
  EXPECT_GT(nan, 0);  // DIRECT-L samples the box's thirds: x = 4/3·... beyond 1.6 occurs
  EXPECT_GT(thrown, 0);
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
}

TEST(Optimiser, TheSameResultOnRepeat) {
  for (GlobalAlgorithm g : {GlobalAlgorithm::kDirectL, GlobalAlgorithm::kCrs2Lm, GlobalAlgorithm::kMlslLds}) {
    OptimiserSettings s;
    s.global = g;
    s.global_maxeval = 150;
    s.local_maxeval = 100;
    const OptimiserResult a = optimise(constrained_quadratic(), s), b = optimise(constrained_quadratic(), s);
    ASSERT_EQ(a.history.size(), b.history.size()) << panto::to_string(g);
    for (std::size_t i = 0; i < a.history.size(); ++i) {
      EXPECT_EQ(a.history[i].x, b.history[i].x) << panto::to_string(g) << " " << i;
      EXPECT_EQ(a.history[i].objective, b.history[i].objective);
    }
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.result, b.result);
  }
}

TEST(Optimiser, ResultCodesByName) {
  EXPECT_EQ(result_name(1), "SUCCESS");
  EXPECT_EQ(result_name(2), "STOPVAL_REACHED");
  EXPECT_EQ(result_name(3), "FTOL_REACHED");
  EXPECT_EQ(result_name(4), "XTOL_REACHED");
  EXPECT_EQ(result_name(5), "MAXEVAL_REACHED");
  EXPECT_EQ(result_name(6), "MAXTIME_REACHED");
  EXPECT_EQ(result_name(-1), "FAILURE");
  EXPECT_EQ(result_name(-2), "INVALID_ARGS");
  EXPECT_EQ(result_name(-3), "OUT_OF_MEMORY");
  EXPECT_EQ(result_name(-4), "ROUNDOFF_LIMITED");
  EXPECT_EQ(result_name(-5), "FORCED_STOP");
  OptimiserSettings s = tight();
  s.global_maxeval = 50;
  s.local_maxeval = 20;
  const OptimiserResult r = optimise(rosenbrock_problem(), s);
  EXPECT_EQ(r.global.result, "MAXEVAL_REACHED");
  EXPECT_EQ(r.local.result, "MAXEVAL_REACHED");
  EXPECT_EQ(r.local.evaluations, 20);
}

TEST(Optimiser, AStopRequestKeepsTheBestPointSoFar) {
  int calls = 0;
  OptimiserSettings s = tight();
  s.stop_requested = [&] { return ++calls > 30; };
  const OptimiserResult r = optimise(rosenbrock_problem(), s);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.result, "FORCED_STOP");
  EXPECT_EQ(r.history.size(), 30u);
  double best = r.history.front().objective;
  for (const auto& e : r.history) best = std::min(best, e.objective);
  EXPECT_EQ(r.objective, best);
  EXPECT_EQ(r.x, r.history[std::size_t(r.best_index)].x);
  EXPECT_TRUE(r.local.algorithm.empty());  // stopped in the global stage
}

std::string message_of(const Problem& p, const OptimiserSettings& s) {
  try {
    validate(p, s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Optimiser, BadSettingsGiveOneClearLine) {
  Problem p = rosenbrock_problem();
  p.variables[1].lower = 3;
  p.variables[1].upper = -1;
  EXPECT_EQ(message_of(p, {}), "design.variable[1] (y).lower, upper = 3, -1: lower must be < upper");
  OptimiserSettings zero;
  zero.global_maxeval = 0;
  EXPECT_EQ(message_of(rosenbrock_problem(), zero),
            "design.global_maxeval = 0: the global stage needs a budget: global_maxeval > 0 or global_maxtime_s > 0");
  zero = {};
  zero.local_maxeval = 0;
  EXPECT_NE(message_of(rosenbrock_problem(), zero).find("design.local_maxeval = 0"), std::string::npos);
  OptimiserSettings bobyqa;
  bobyqa.local = LocalAlgorithm::kBobyqa;
  EXPECT_NE(message_of(constrained_quadratic(), bobyqa).find("design.local = \"bobyqa\""), std::string::npos);
  p = rosenbrock_problem();
  p.variables[0].initial = 7;
  EXPECT_EQ(message_of(p, {}), "design.variable[0] (x).initial = 7: within its bounds [-2, 2]");
  for (const std::string& m : {message_of(rosenbrock_problem(), zero)}) EXPECT_EQ(m.find('\n'), std::string::npos);
  EXPECT_THROW(optimise(p, {}), InputError);
}

}  // namespace
}  // namespace panto::design
