// An optimise case: the pcs sections (the baseline pantograph, the catenary, the run, the aero
// model) and [design] (the free parameters, objective, constraints, algorithms and budgets),
// read once and validated once (design/case_keys.cpp lists the keys).
#pragma once

#include <vector>

#include "core/config.h"
#include "design/case_keys.h"
#include "design/optimiser.h"
#include "design/pantograph_problem.h"
#include "pcs/pcs_case.h"

namespace panto::design {

struct DesignCase {
  PantographDesign problem;  ///< problem.cases[0] is the case as written (its run.speed_kmh unless speeds_kmh)
  OptimiserSettings settings;
  double sensitivity_step = 0.01;

  /// Reads the pcs sections (once per speed of design.speeds_kmh, each on a copy of `config`
  /// with run.speed_kmh set: the aero model is bound to its speed) and [design]. Throws
  /// InputError naming the field: a variable of a mass the pantograph has not, bounds reversed
  /// or around a zero baseline, an unknown constraint, a stage without a budget.
  static DesignCase from_config(ConfigSection root, Config& config);
};

/// d ln f / d ln x_i at x by central differences of relative step h (x_i (1 ± h)): the
/// percentage change of the objective per percent of each variable.
struct Sensitivity {
  std::vector<double> normalised;           ///< one per variable
  std::vector<EvaluationRecord> evaluations;  ///< the 2 n points, stage "sensitivity"
};
Sensitivity sensitivity(const Problem& p, const OptimiserSettings& s, const std::vector<double>& x, double f, double h,
                        int first_index);

}  // namespace panto::design
