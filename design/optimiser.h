// The design optimiser: a bounded problem (variables, an objective and inequality constraints
// g_i(x) <= 0 from one evaluation) minimised by NLopt in two stages, a global search then a
// local polish (NLopt's own recommendation for multimodal objectives, "NLopt Algorithms":
// "a global optimisation ... followed by a local optimisation to polish the optimum").
//
//  - Global stage: DIRECT-L (deterministic), CRS2-LM or MLSL-LDS (seeded), bounded by a
//    maxeval and/or maxtime. None of them takes nonlinear constraints, so they see the
//    objective plus a quadratic penalty on the violations (the constraints are expected to be
//    normalised, g = value / limit - 1).
//  - Local stage from the global stage's best point: BOBYQA for a problem with bounds only,
//    COBYLA with the constraints as NLopt constraints.
//
// NLopt works on the variables scaled to [0, 1] over their bounds, so one tolerance and one
// initial step fit a mass in kg and a stiffness in N/m alike. An evaluation that fails or
// returns a NaN never reaches NLopt: it gets a finite penalty (twice the worst finite value
// so far, at least `failure_objective`) and all its constraints violated. Every evaluation
// is recorded. The result is the best feasible point ever evaluated (else the least violating
// one), whatever the stage's result code: NLopt's ROUNDOFF_LIMITED ("the optimisation still
// typically returns a useful result", NLopt Reference) and FORCED_STOP (a stop request) keep it.
// NLopt appears in this folder only (DESIGN.md).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace panto::design {

struct Variable {
  std::string name;  ///< with its unit, e.g. "pan_head.mass_kg"
  double lower = 0, upper = 1;
  double initial = 0.5;  ///< the baseline: the first point evaluated
};

/// What one evaluation of the problem gives.
struct Evaluation {
  double objective = 0;
  std::vector<double> constraints;  ///< g_i(x) <= 0 is feasible, one per Problem::constraint_names
  std::vector<double> outputs;      ///< what the problem reports beside them (Problem::output_names)
  std::string failure;              ///< non-empty: the evaluation failed (its numbers are not used)
};

struct Problem {
  std::vector<Variable> variables;
  std::vector<std::string> constraint_names;
  std::vector<std::string> output_names;  ///< reported per evaluation, not optimised
  std::function<Evaluation(const std::vector<double>& x)> evaluate;
};

enum class GlobalAlgorithm { kNone, kDirectL, kCrs2Lm, kMlslLds };
constexpr std::array<std::string_view, 4> enum_names(GlobalAlgorithm) {
  return {"none", "direct_l", "crs2_lm", "mlsl_lds"};
}
/// kAuto: BOBYQA without constraints, COBYLA with them.
enum class LocalAlgorithm { kAuto, kNone, kBobyqa, kCobyla };
constexpr std::array<std::string_view, 4> enum_names(LocalAlgorithm) { return {"auto", "none", "bobyqa", "cobyla"}; }

struct OptimiserSettings {
  GlobalAlgorithm global = GlobalAlgorithm::kDirectL;
  int global_maxeval = 200;       ///< 0: no bound (then global_maxtime_s must bound it)
  double global_maxtime_s = 0;    ///< 0: no bound
  LocalAlgorithm local = LocalAlgorithm::kAuto;
  int local_maxeval = 200;
  double local_maxtime_s = 0;
  double xtol = 1e-4;             ///< local stage: absolute step tolerance on the [0, 1]-scaled variables
  double ftol_rel = 1e-8;         ///< local stage: relative objective tolerance (0: none)
  double initial_step = 0.1;      ///< local stage's first step, fraction of each variable's range
  double constraint_tol = 1e-6;   ///< g_i <= constraint_tol counts as feasible
  double penalty = 100;           ///< global stage: objective + penalty · Σ max(0, g_i)²
  double failure_objective = 1e3; ///< least penalty of a failed or NaN evaluation
  unsigned seed = 1;              ///< NLopt's random seed (CRS2, MLSL); the same seed, the same run
  /// Polled before each evaluation; true stops the optimisation (FORCED_STOP) with the best
  /// point so far. Unset: the process's interrupt flag (core/interrupt.h, Ctrl-C).
  std::function<bool()> stop_requested;
};

/// Throws InputError (one line, naming the field as `design.<name>` and the variable by index)
/// for reversed or non-finite bounds, an initial point outside them, a stage without a budget.
void validate(const Problem& p, const OptimiserSettings& s);

struct EvaluationRecord {
  int index = 0;
  std::string stage;  ///< "baseline", "global", "local" or a caller's own (e.g. "sensitivity")
  std::vector<double> x;
  double objective = 0;  ///< as evaluated (NaN when it was)
  double penalised = 0;  ///< what NLopt was given
  std::vector<double> constraints;
  std::vector<double> outputs;  ///< empty for a failed evaluation
  bool feasible = false;
  double violation = 0;  ///< Σ max(0, g_i)
  double wall_s = 0;
  std::string failure;
};

struct StageResult {
  std::string algorithm;  ///< NLopt's name, e.g. "GN_DIRECT_L"; "" when not run
  std::string result;     ///< NLopt's result code by name: "XTOL_REACHED", "ROUNDOFF_LIMITED", ...
  int evaluations = 0;
  double wall_s = 0;
};

struct OptimiserResult {
  std::vector<double> x;  ///< the best point (feasible if any was)
  double objective = 0;
  bool feasible = false;
  int best_index = 0;     ///< into history
  EvaluationRecord baseline;
  StageResult global, local;
  std::string result;     ///< the last stage run's result code; "FORCED_STOP" after a stop request
  bool stopped = false;   ///< a stop request ended it
  std::vector<EvaluationRecord> history;
  double wall_s = 0;
};

/// NLopt's name of a result code ("SUCCESS", "MAXEVAL_REACHED", "FAILURE", ...).
std::string result_name(int nlopt_result);

/// Evaluates the baseline (the variables' initial values), runs the stages and returns the best
/// point. Validates first (InputError). Deterministic: the same problem and settings give the
/// same history.
OptimiserResult optimise(const Problem& p, const OptimiserSettings& s);

/// One recorded evaluation outside the stages (the caller's sensitivity points), with the
/// driver's feasibility rule.
EvaluationRecord evaluate_point(const Problem& p, const OptimiserSettings& s, const std::vector<double>& x,
                                const std::string& stage, int index);

}  // namespace panto::design
