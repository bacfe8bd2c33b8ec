#include "design/pantograph_problem.h"

#include <cmath>
#include <numeric>
#include <sstream>

#include "core/config.h"
#include "core/error.h"

namespace panto::design {

namespace {

std::string speed_tag(const pcs::PcsCase& c) { return "@" + format_value(c.speed_kmh) + "kmh"; }

const pcs::ForceStatistics& force_of(const pcs::PcsEvaluation& e, ForceKind k) {
  return k == ForceKind::kFiltered ? e.filtered : e.raw;
}

}  // namespace

std::string PantographVariable::name(const pcs::LumpedPantograph& p) const {
  const std::string& m = p.names[std::size_t(mass)];
  switch (quantity) {
    case Quantity::kMass: return m + ".mass_kg";
    case Quantity::kStiffness: return m + ".stiffness_N_per_m";
    case Quantity::kDamping: return m + ".damping_Ns_per_m";
  }
  return m;
}

double PantographVariable::value(const pcs::LumpedPantograph& p) const {
  const auto i = std::size_t(mass);
  switch (quantity) {
    case Quantity::kMass: return p.mass_kg[i];
    case Quantity::kStiffness: return p.stiffness_N_per_m[i];
    case Quantity::kDamping: return p.damping_Ns_per_m[i];
  }
  return 0;
}

void PantographVariable::set(pcs::LumpedPantograph& p, double v) const {
  const auto i = std::size_t(mass);
  switch (quantity) {
    case Quantity::kMass: p.mass_kg[i] = v; break;
    case Quantity::kStiffness: p.stiffness_N_per_m[i] = v; break;
    case Quantity::kDamping: p.damping_Ns_per_m[i] = v; break;
  }
}

PantographVariable around_baseline(const pcs::LumpedPantograph& p, Quantity q, int mass, double fraction) {
  PantographVariable v{q, mass, 0, 0};
  const double b = v.value(p);
  v.lower = b * (1 - fraction);
  v.upper = b * (1 + fraction);
  return v;
}

CaseLoad case_load(const pcs::PcsCase& c) {
  CaseLoad l;
  l.inner = c.aero.make(c);
  l.outer = c.make_frame_aero(*l.inner);
  return l;
}

pcs::PcsCase apply(const pcs::PcsCase& c, const std::vector<PantographVariable>& vars, const std::vector<double>& x) {
  PANTO_CHECK(vars.size() == x.size(), "one value per design variable");
  pcs::PcsCase out = c;
  for (std::size_t i = 0; i < vars.size(); ++i) vars[i].set(out.pantograph, x[i]);
  return out;
}

std::vector<std::string> output_names(const PantographDesign& d) {
  std::vector<std::string> out;
  for (const auto& c : d.cases)
    for (const char* s : {"mean_N", "std_N", "max_N", "min_N", "stat_min_N", "loss_of_contact_percent", "amplitude_mm",
                          "uplift_N"})
      out.push_back(std::string(s) + speed_tag(c));
  return out;
}

std::vector<std::string> constraint_names(const PantographDesign& d) {
  std::vector<std::string> out;
  for (const auto& c : d.cases)
    for (ConstraintKind k : d.constraints) out.push_back(to_string(k) + speed_tag(c));
  return out;
}

Evaluation evaluate(const PantographDesign& d, const std::vector<double>& x, pcs::PcsEvaluator& evaluator) {
  PANTO_CHECK(d.cases.size() == d.weights.size() && !d.cases.empty(), "one weight per speed");
  Evaluation e;
  const double wsum = std::accumulate(d.weights.begin(), d.weights.end(), 0.0);
  e.objective = 0;
  for (std::size_t s = 0; s < d.cases.size(); ++s) {
    const pcs::PcsCase c = apply(d.cases[s], d.variables, x);
    CaseLoad load = d.aero(c);
    const pcs::PcsEvaluation r = evaluator.evaluate(c, load.load());
    if (!r.failure.empty()) {
      e.failure = "at " + format_value(c.speed_kmh) + " km/h: " + r.failure;
      return e;
    }
    const pcs::ForceStatistics& f = force_of(r, d.force);
    const double obj = d.objective == ObjectiveKind::kStd ? f.std_N : f.std_N / f.mean_N;
    e.objective += d.weights[s] / wsum * obj;
    const double target = r.en.target_mean_N;
    for (ConstraintKind k : d.constraints) {
      switch (k) {
        case ConstraintKind::kMaxForce: e.constraints.push_back(f.max_N / d.max_force_N - 1); break;
        case ConstraintKind::kStatMin: e.constraints.push_back(-f.stat_min_N / target); break;
        case ConstraintKind::kAmplitude: e.constraints.push_back(r.amplitude_mm / d.max_amplitude_mm - 1); break;
      }
    }
    for (double v : {f.mean_N, f.std_N, f.max_N, f.min_N, f.stat_min_N, f.loss_of_contact_percent, r.amplitude_mm,
                     r.uplift_N})
      e.outputs.push_back(v);
  }
  return e;
}

Problem make_problem(const PantographDesign& d) {
  Problem p;
  PANTO_CHECK(!d.cases.empty(), "a design problem with a case");
  const pcs::LumpedPantograph& base = d.cases.front().pantograph;
  for (const PantographVariable& v : d.variables) p.variables.push_back({v.name(base), v.lower, v.upper, v.value(base)});
  p.constraint_names = constraint_names(d);
  p.output_names = output_names(d);
  auto evaluator = std::make_shared<pcs::PcsEvaluator>();
  p.evaluate = [&d, evaluator](const std::vector<double>& x) { return evaluate(d, x, *evaluator); };
  return p;
}

}  // namespace panto::design
