#include "design/optimiser.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>

#include <nlopt.hpp>

#include "core/config.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace panto::design {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Thrown from inside an NLopt callback when a stop is requested: nlopt.hpp's callback wrapper
/// turns nlopt::forced_stop into NLOPT_FORCED_STOP (anything else would read FAILURE).
using StopRequested = nlopt::forced_stop;

/// The evaluations of one optimisation: scaling, penalties, the record and the best point.
class Driver {
 public:
  Driver(const Problem& p, const OptimiserSettings& s) : p_(p), s_(s) {}

  std::vector<double> to_x(const double* u) const {
    std::vector<double> x(p_.variables.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Variable& v = p_.variables[i];
      x[i] = v.lower + std::clamp(u[i], 0.0, 1.0) * (v.upper - v.lower);
    }
    return x;
  }
  std::vector<double> to_u(const std::vector<double>& x) const {
    std::vector<double> u(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Variable& v = p_.variables[i];
      u[i] = v.upper > v.lower ? (x[i] - v.lower) / (v.upper - v.lower) : 0.0;
    }
    return u;
  }

  /// Evaluates x (cached: NLopt asks for the objective and the constraints of one point apart).
  const EvaluationRecord& at(const std::vector<double>& x) {
    if (!history_.empty() && history_.back().x == x) return history_.back();
    if (stop_requested()) throw StopRequested();
    history_.push_back(record(x, stage_, int(history_.size())));
    const EvaluationRecord& r = history_.back();
    if (std::isfinite(r.objective) && r.failure.empty()) worst_ = std::max(worst_, r.penalised);
    if (better(r)) best_ = int(history_.size()) - 1;
    ++stage_evaluations_;
    return r;
  }

  EvaluationRecord record(const std::vector<double>& x, const std::string& stage, int index) const {
    EvaluationRecord r;
    r.index = index;
    r.stage = stage;
    r.x = x;
    const auto t0 = Clock::now();
    Evaluation e;
    try {
      e = p_.evaluate(x);
    } catch (const std::exception& ex) {
      e.failure = ex.what();
    }
    r.wall_s = seconds_since(t0);
    r.objective = e.objective;
    r.failure = e.failure;
    if (r.failure.empty() && !std::isfinite(e.objective)) r.failure = "objective not finite";
    if (r.failure.empty() && e.constraints.size() != p_.constraint_names.size())
      r.failure = "evaluation gave " + std::to_string(e.constraints.size()) + " constraints, expected " +
                  std::to_string(p_.constraint_names.size());
    if (r.failure.empty())
      for (double g : e.constraints)
        if (!std::isfinite(g)) r.failure = "constraint not finite";
    if (r.failure.empty()) {
      r.constraints = e.constraints;
      r.outputs = e.outputs;
      for (double g : r.constraints) r.violation += std::max(0.0, g);
      r.feasible = std::all_of(r.constraints.begin(), r.constraints.end(),
                               [&](double g) { return g <= s_.constraint_tol; });
      double quad = 0;
      for (double g : r.constraints) quad += std::max(0.0, g) * std::max(0.0, g);
      r.penalised = r.objective + s_.penalty * quad;
    } else {
      // never a NaN to NLopt: a value worse than any finite one so far, constraints violated
      r.constraints = std::vector<double>(p_.constraint_names.size(), 1.0);
      r.objective = std::numeric_limits<double>::quiet_NaN();
      r.violation = double(r.constraints.size());
      r.penalised = std::max(s_.failure_objective, worst_ > 0 ? 2 * worst_ : worst_ + std::abs(worst_) + 1);
    }
    return r;
  }

  bool better(const EvaluationRecord& r) const {
    if (!r.failure.empty()) return best_ < 0;
    if (best_ < 0) return true;
    const EvaluationRecord& b = history_[std::size_t(best_)];
    if (!b.failure.empty()) return true;
    if (r.feasible != b.feasible) return r.feasible;
    if (r.feasible) return r.objective < b.objective;
    return r.violation < b.violation || (r.violation == b.violation && r.objective < b.objective);
  }

  bool stop_requested() const { return s_.stop_requested ? s_.stop_requested() : interrupt_requested() != 0; }

  const Problem& p_;
  const OptimiserSettings& s_;
  std::vector<EvaluationRecord> history_;
  int best_ = -1;
  double worst_ = -std::numeric_limits<double>::infinity();
  std::string stage_ = "baseline";
  int stage_evaluations_ = 0;
};

nlopt::algorithm algorithm_of(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::kDirectL: return nlopt::GN_DIRECT_L;
    case GlobalAlgorithm::kCrs2Lm: return nlopt::GN_CRS2_LM;
    case GlobalAlgorithm::kMlslLds: return nlopt::G_MLSL_LDS;
    case GlobalAlgorithm::kNone: break;
  }
  PANTO_CHECK(false, "a global algorithm to run");
  return nlopt::GN_DIRECT_L;
}

std::string nlopt_name(nlopt::algorithm a) {
  switch (a) {
    case nlopt::GN_DIRECT_L: return "GN_DIRECT_L";
    case nlopt::GN_CRS2_LM: return "GN_CRS2_LM";
    case nlopt::G_MLSL_LDS: return "G_MLSL_LDS";
    case nlopt::LN_BOBYQA: return "LN_BOBYQA";
    case nlopt::LN_COBYLA: return "LN_COBYLA";
    default: return nlopt::algorithm_name(a);
  }
}

/// Runs `opt` from u, mapping NLopt's exceptions to its result codes; the best point is the
/// driver's, not NLopt's (which a thrown stop or a roundoff failure does not return).
std::string run_stage(nlopt::opt& opt, std::vector<double> u, bool& stopped) {
  double f = 0;
  try {
    return result_name(int(opt.optimize(u, f)));
  } catch (const nlopt::forced_stop&) {
    stopped = true;
    return "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    return "ROUNDOFF_LIMITED";
  } catch (const std::invalid_argument&) {
    return "INVALID_ARGS";
  } catch (const std::bad_alloc&) {
    return "OUT_OF_MEMORY";
  } catch (const std::runtime_error&) {
    return "FAILURE";
  }
}

struct Callback {
  Driver* d;
};

double objective_penalised(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  (void)n;
  Driver& d = *static_cast<Callback*>(data)->d;
  return d.at(d.to_x(u)).penalised;
}

double objective_plain(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;
  (void)n;
  Driver& d = *static_cast<Callback*>(data)->d;
  const EvaluationRecord& r = d.at(d.to_x(u));
  return r.failure.empty() ? r.objective : r.penalised;
}

void constraints_of(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  (void)grad;
  (void)n;
  Driver& d = *static_cast<Callback*>(data)->d;
  const EvaluationRecord& r = d.at(d.to_x(u));
  for (unsigned i = 0; i < m; ++i) result[i] = r.constraints[i];
}

}  // namespace

std::string result_name(int code) {
  switch (code) {
    case 1: return "SUCCESS";
    case 2: return "STOPVAL_REACHED";
    case 3: return "FTOL_REACHED";
    case 4: return "XTOL_REACHED";
    case 5: return "MAXEVAL_REACHED";
    case 6: return "MAXTIME_REACHED";
    case -1: return "FAILURE";
    case -2: return "INVALID_ARGS";
    case -3: return "OUT_OF_MEMORY";
    case -4: return "ROUNDOFF_LIMITED";
    case -5: return "FORCED_STOP";
    default: return "UNKNOWN(" + std::to_string(code) + ")";
  }
}

void validate(const Problem& p, const OptimiserSettings& s) {
  if (p.variables.empty()) throw InputError("design.variable", "[]", "at least one design variable");
  for (std::size_t i = 0; i < p.variables.size(); ++i) {
    const Variable& v = p.variables[i];
    const std::string at = "design.variable[" + std::to_string(i) + "] (" + v.name + ")";
    if (!std::isfinite(v.lower) || !std::isfinite(v.upper))
      throw InputError(at + ".lower, upper = " + format_value(v.lower) + ", " + format_value(v.upper) +
                       ": finite bounds expected");
    if (!(v.lower < v.upper))
      throw InputError(at + ".lower, upper = " + format_value(v.lower) + ", " + format_value(v.upper) +
                       ": lower must be < upper");
    if (!(v.initial >= v.lower && v.initial <= v.upper))
      throw InputError(at + ".initial", format_value(v.initial),
                       "within its bounds [" + format_value(v.lower) + ", " + format_value(v.upper) + "]");
  }
  if (!p.evaluate) throw InternalError("design::Problem without an evaluate function");
  if (s.global != GlobalAlgorithm::kNone && s.global_maxeval <= 0 && s.global_maxtime_s <= 0)
    throw InputError("design.global_maxeval", std::to_string(s.global_maxeval),
                     "the global stage needs a budget: global_maxeval > 0 or global_maxtime_s > 0");
  if (s.local != LocalAlgorithm::kNone && s.local_maxeval <= 0 && s.local_maxtime_s <= 0)
    throw InputError("design.local_maxeval", std::to_string(s.local_maxeval),
                     "the local stage needs a budget: local_maxeval > 0 or local_maxtime_s > 0");
  if (s.local == LocalAlgorithm::kBobyqa && !p.constraint_names.empty())
    throw InputError("design.local", "\"bobyqa\"",
                     "\"cobyla\" or \"auto\": BOBYQA takes bounds only and this problem has " +
                         std::to_string(p.constraint_names.size()) + " constraints");
  if (!(s.xtol > 0)) throw InputError("design.xtol", format_value(s.xtol), "must be > 0");
  if (!(s.ftol_rel >= 0)) throw InputError("design.ftol_rel", format_value(s.ftol_rel), "must be >= 0");
  if (!(s.initial_step > 0 && s.initial_step <= 1))
    throw InputError("design.initial_step", format_value(s.initial_step), "must be in (0, 1]");
  if (s.global_maxtime_s < 0) throw InputError("design.global_maxtime_s", format_value(s.global_maxtime_s), "must be >= 0");
  if (s.local_maxtime_s < 0) throw InputError("design.local_maxtime_s", format_value(s.local_maxtime_s), "must be >= 0");
}

EvaluationRecord evaluate_point(const Problem& p, const OptimiserSettings& s, const std::vector<double>& x,
                                const std::string& stage, int index) {
  Driver d(p, s);
  return d.record(x, stage, index);
}

OptimiserResult optimise(const Problem& p, const OptimiserSettings& s) {
  validate(p, s);
  const auto t0 = Clock::now();
  const unsigned n = unsigned(p.variables.size());
  const unsigned m = unsigned(p.constraint_names.size());
  Driver d(p, s);
  Callback cb{&d};
  OptimiserResult out;

  std::vector<double> x0;
  for (const Variable& v : p.variables) x0.push_back(v.initial);
  try {
    out.baseline = d.at(x0);
  } catch (const StopRequested&) {
    out.stopped = true;
  }

  std::vector<double> u_start = d.to_u(x0);
  const std::vector<double> zeros(n, 0.0), ones(n, 1.0);
  if (!out.stopped && s.global != GlobalAlgorithm::kNone) {
    d.stage_ = "global";
    d.stage_evaluations_ = 0;
    const auto ts = Clock::now();
    nlopt::srand(s.seed);
    nlopt::opt opt(algorithm_of(s.global), n);
    opt.set_lower_bounds(zeros);
    opt.set_upper_bounds(ones);
    opt.set_min_objective(objective_penalised, &cb);
    if (s.global_maxeval > 0) opt.set_maxeval(s.global_maxeval);
    if (s.global_maxtime_s > 0) opt.set_maxtime(s.global_maxtime_s);
    if (s.global == GlobalAlgorithm::kMlslLds) {
      nlopt::opt local(nlopt::LN_BOBYQA, n);
      local.set_xtol_abs(s.xtol);
      local.set_initial_step(s.initial_step);
      opt.set_local_optimizer(local);
    }
    out.global.algorithm = nlopt_name(algorithm_of(s.global));
    out.global.result = run_stage(opt, u_start, out.stopped);
    out.global.evaluations = d.stage_evaluations_;
    out.global.wall_s = seconds_since(ts);
    out.result = out.global.result;
    if (d.best_ >= 0) u_start = d.to_u(d.history_[std::size_t(d.best_)].x);
  }
  LocalAlgorithm local = s.local;
  if (local == LocalAlgorithm::kAuto) local = m == 0 ? LocalAlgorithm::kBobyqa : LocalAlgorithm::kCobyla;
  if (!out.stopped && local != LocalAlgorithm::kNone) {
    d.stage_ = "local";
    d.stage_evaluations_ = 0;
    const auto ts = Clock::now();
    nlopt::srand(s.seed);
    const nlopt::algorithm a = local == LocalAlgorithm::kBobyqa ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA;
    nlopt::opt opt(a, n);
    opt.set_lower_bounds(zeros);
    opt.set_upper_bounds(ones);
    opt.set_min_objective(objective_plain, &cb);
    if (m > 0) opt.add_inequality_mconstraint(constraints_of, &cb, std::vector<double>(m, s.constraint_tol * 0.1));
    opt.set_xtol_abs(s.xtol);
    if (s.ftol_rel > 0) opt.set_ftol_rel(s.ftol_rel);
    if (s.local_maxeval > 0) opt.set_maxeval(s.local_maxeval);
    if (s.local_maxtime_s > 0) opt.set_maxtime(s.local_maxtime_s);
    opt.set_initial_step(s.initial_step);
    out.local.algorithm = nlopt_name(a);
    out.local.result = run_stage(opt, u_start, out.stopped);
    out.local.evaluations = d.stage_evaluations_;
    out.local.wall_s = seconds_since(ts);
    out.result = out.local.result;
  }
  if (out.stopped) out.result = "FORCED_STOP";
  out.history = std::move(d.history_);
  if (d.best_ >= 0) {
    const EvaluationRecord& b = out.history[std::size_t(d.best_)];
    out.best_index = d.best_;
    out.x = b.x;
    out.objective = b.objective;
    out.feasible = b.feasible && b.failure.empty();
  }
  out.wall_s = seconds_since(t0);
  return out;
}

}  // namespace panto::design
