#include "design/design_case.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace panto::design {

namespace {

int mass_index(ConfigSection s, const pcs::LumpedPantograph& p) {
  const std::string name = s.string("mass");
  for (int i = 0; i < p.dof(); ++i)
    if (p.names[std::size_t(i)] == name) return i;
  std::string names;
  for (const auto& n : p.names) names += (names.empty() ? "\"" : ", \"") + n + "\"";
  s.fail("mass", "one of the pantograph's masses: " + names);
}

/// The default set: the pan head's and the contact strip's masses and springs
/// (Table 1's m3, m4, K3, K4); a pantograph without a contact strip gives its pan head's.
std::vector<PantographVariable> default_variables(const pcs::LumpedPantograph& p, double fraction) {
  std::vector<PantographVariable> out;
  for (const char* name : {"pan_head", "contact_strip"})
    for (int i = 0; i < p.dof(); ++i)
      if (p.names[std::size_t(i)] == name) {
        out.push_back(around_baseline(p, Quantity::kMass, i, fraction));
        out.push_back(around_baseline(p, Quantity::kStiffness, i, fraction));
      }
  if (out.empty()) {
    out.push_back(around_baseline(p, Quantity::kMass, p.top(), fraction));
    out.push_back(around_baseline(p, Quantity::kStiffness, p.top(), fraction));
  }
  return out;
}

}  // namespace

DesignCase DesignCase::from_config(ConfigSection root, Config& config) {
  DesignCase out;
  const pcs::PcsCase base = pcs::PcsCase::from_config(root, config);
  ConfigSection d = root.section("design");
  PantographDesign& pd = out.problem;

  const std::vector<double> speeds = d.optional_numbers("speeds_kmh").value_or(std::vector<double>{base.speed_kmh});
  if (speeds.empty()) d.fail("speeds_kmh", "at least one speed (or no key: run.speed_kmh)");
  pd.weights = d.optional_numbers("weights").value_or(std::vector<double>(speeds.size(), 1.0));
  if (pd.weights.size() != speeds.size())
    d.fail("weights", "one weight per speed of speeds_kmh (" + std::to_string(speeds.size()) + ")");
  for (double v : speeds) {
    if (v == base.speed_kmh) {
      pd.cases.push_back(base);
      continue;
    }
    Config at = config.clone();
    at.set("run.speed_kmh", format_value(v));
    pd.cases.push_back(pcs::PcsCase::from_config(at.root(), at));
  }

  pd.objective = d.choice<ObjectiveKind>("objective");
  pd.force = d.choice<ForceKind>("force");
  pd.constraints.clear();
  const std::vector<std::string> constraints = d.strings("constraints");
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const auto names = enum_name_list<ConstraintKind>();
    const auto it = std::find(names.begin(), names.end(), constraints[i]);
    if (it == names.end())
      d.fail("constraints[" + std::to_string(i) + "]", "one of \"max_force\", \"stat_min\", \"amplitude\"");
    const auto k = ConstraintKind(it - names.begin());
    if (std::find(pd.constraints.begin(), pd.constraints.end(), k) != pd.constraints.end())
      d.fail("constraints[" + std::to_string(i) + "]", "\"" + constraints[i] + "\" listed once");
    pd.constraints.push_back(k);
  }
  pd.max_force_N = d.number("max_force_N");
  pd.max_amplitude_mm = d.number("max_amplitude_mm");

  const double fraction = d.number("bound_fraction");
  const pcs::LumpedPantograph& p = base.pantograph;
  const std::vector<ConfigSection> vars = d.sections("variable");
  if (vars.empty()) pd.variables = default_variables(p, fraction);
  for (std::size_t i = 0; i < vars.size(); ++i) {
    ConfigSection v = vars[i];
    PantographVariable var = around_baseline(p, v.choice<Quantity>("quantity"), mass_index(v, p), fraction);
    if (auto lo = v.optional_number("lower")) var.lower = *lo;
    if (auto hi = v.optional_number("upper")) var.upper = *hi;
    const std::string name = var.name(p);
    for (std::size_t j = 0; j < pd.variables.size(); ++j)
      if (pd.variables[j].name(p) == name) v.fail("mass", "a parameter free once (" + name + " is variable[" + std::to_string(j) + "])");
    if (var.lower >= var.upper)
      v.fail("lower", format_value(var.lower) + " with upper " + format_value(var.upper) +
                          ": lower must be < upper (the baseline " + format_value(var.value(p)) + ")");
    const bool positive = var.quantity == Quantity::kMass || (var.quantity == Quantity::kStiffness && var.mass > 0);
    if (positive && var.lower <= 0) v.fail("lower", "must be > 0 for " + name);
    if (var.lower < 0) v.fail("lower", "must be >= 0 for " + name);
    pd.variables.push_back(var);
  }
  for (std::size_t i = 0; i < pd.variables.size(); ++i) {
    const double b = pd.variables[i].value(p);
    if (b < pd.variables[i].lower || b > pd.variables[i].upper)
      throw InputError(d.key_path("variable[" + std::to_string(i) + "]") + " (" + pd.variables[i].name(p) +
                       ") bounds [" + format_value(pd.variables[i].lower) + ", " + format_value(pd.variables[i].upper) +
                       "]: must hold the baseline " + format_value(b));
  }

  OptimiserSettings& s = out.settings;
  s.global = d.choice<GlobalAlgorithm>("global");
  s.global_maxeval = int(d.integer("global_maxeval"));
  s.global_maxtime_s = d.number("global_maxtime_s");
  s.local = d.choice<LocalAlgorithm>("local");
  s.local_maxeval = int(d.integer("local_maxeval"));
  s.local_maxtime_s = d.number("local_maxtime_s");
  s.xtol = d.number("xtol");
  s.ftol_rel = d.number("ftol_rel");
  s.initial_step = d.number("initial_step");
  s.constraint_tol = d.number("constraint_tol");
  s.penalty = d.number("penalty");
  s.seed = unsigned(d.integer("seed"));
  out.sensitivity_step = d.number("sensitivity_step");

  // the driver's own checks (budgets, BOBYQA with constraints), now rather than at the run
  Problem probe;
  for (const auto& v : pd.variables) probe.variables.push_back({v.name(p), v.lower, v.upper, v.value(p)});
  probe.constraint_names = constraint_names(pd);
  probe.evaluate = [](const std::vector<double>&) { return Evaluation{}; };
  validate(probe, s);
  return out;
}

Sensitivity sensitivity(const Problem& p, const OptimiserSettings& s, const std::vector<double>& x, double f, double h,
                        int first_index) {
  Sensitivity out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<double> lo = x, hi = x;
    lo[i] *= 1 - h;
    hi[i] *= 1 + h;
    out.evaluations.push_back(evaluate_point(p, s, lo, "sensitivity", first_index + int(out.evaluations.size())));
    out.evaluations.push_back(evaluate_point(p, s, hi, "sensitivity", first_index + int(out.evaluations.size())));
    const double fl = out.evaluations[out.evaluations.size() - 2].objective, fh = out.evaluations.back().objective;
    out.normalised.push_back(x[i] != 0 && f != 0 ? (fh - fl) / (2 * h * f) : std::nan(""));
  }
  return out;
}

}  // namespace panto::design
