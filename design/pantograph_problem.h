// The pantograph design problem of issue 22 on the pcs model: free masses, springs and
// dampers of the lumped pantograph (pcs/pantograph.h) within bounds; the objective σ(F_c)/F_m
// or σ(F_c) of the contact force over the evaluation window, at one speed or weighted over
// several; EN 50367 constraints (F_max < 350 N, F_m − 3σ ≥ 0, contact-point amplitude
// < 80 mm) in normalised form g = value / limit − 1 ≤ 0. The mean force meets the target by
// the uplift, as pcs solves it (uplift = "target"), so it is not a constraint here.
//
// Each evaluation is one pcs::PcsEvaluator::evaluate per speed with a fresh load from the
// case's own factory (the surrogate's is registered above pcs), so the seeds of its noise
// streams are the same for every design: common random numbers, a deterministic objective.
// Loss of contact is reported for every evaluation (an output), not constrained: its
// percentage is a step function of the design, F_m − 3σ ≥ 0 is the smooth stand-in.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "design/optimiser.h"
#include "pcs/aero_load.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"

namespace panto::design {

enum class Quantity { kMass, kStiffness, kDamping };
constexpr std::array<std::string_view, 3> enum_names(Quantity) { return {"mass", "stiffness", "damping"}; }

/// σ(F_c)/F_m (dimensionless) or σ(F_c) (N).
enum class ObjectiveKind { kStdOverMean, kStd };
constexpr std::array<std::string_view, 2> enum_names(ObjectiveKind) { return {"std_over_mean", "std_N"}; }

/// Which contact force the objective and constraints read: 0–lowpass_Hz (EN 50317) or raw.
enum class ForceKind { kFiltered, kRaw };
constexpr std::array<std::string_view, 2> enum_names(ForceKind) { return {"filtered", "raw"}; }

enum class ConstraintKind { kMaxForce, kStatMin, kAmplitude };
constexpr std::array<std::string_view, 3> enum_names(ConstraintKind) { return {"max_force", "stat_min", "amplitude"}; }

struct PantographVariable {
  Quantity quantity = Quantity::kMass;
  int mass = 0;  ///< index into the pantograph's masses (the spring/damper below it for K, c)
  double lower = 0, upper = 0;
  /// "<mass>.mass_kg", "<mass>.stiffness_N_per_m", "<mass>.damping_Ns_per_m"
  std::string name(const pcs::LumpedPantograph& p) const;
  double value(const pcs::LumpedPantograph& p) const;
  void set(pcs::LumpedPantograph& p, double v) const;
};

/// The load of one evaluation: a fresh model, at rest.
struct CaseLoad {
  std::unique_ptr<pcs::AeroLoad> inner, outer;  ///< outer wraps inner (the frame's lift) or is null
  pcs::AeroLoad& load() { return outer ? *outer : *inner; }
};
using AeroFactory = std::function<CaseLoad(const pcs::PcsCase&)>;
/// The case's own [aero] and [frame_aero]: what `panto run` would load it with.
CaseLoad case_load(const pcs::PcsCase& c);

struct PantographDesign {
  std::vector<pcs::PcsCase> cases;  ///< one per speed, the baseline pantograph in each
  std::vector<double> weights;      ///< of the cases' objectives (normalised by their sum)
  std::vector<PantographVariable> variables;
  ObjectiveKind objective = ObjectiveKind::kStdOverMean;
  ForceKind force = ForceKind::kFiltered;
  std::vector<ConstraintKind> constraints = {ConstraintKind::kMaxForce, ConstraintKind::kStatMin,
                                             ConstraintKind::kAmplitude};
  double max_force_N = pcs::kEnMaxForce_N;
  double max_amplitude_mm = pcs::kEnMaxAmplitude_mm;
  AeroFactory aero = case_load;
};

/// A case with the design x applied to its pantograph.
pcs::PcsCase apply(const pcs::PcsCase& c, const std::vector<PantographVariable>& vars, const std::vector<double>& x);

/// The names of what every evaluation reports beside objective and constraints, per speed:
/// "<stat>@<speed>kmh" for mean_N, std_N, max_N, min_N, stat_min_N, loss_of_contact_percent,
/// amplitude_mm, uplift_N.
std::vector<std::string> output_names(const PantographDesign& d);
std::vector<std::string> constraint_names(const PantographDesign& d);

/// One evaluation at x (each case run in turn with `evaluator`'s buffers).
Evaluation evaluate(const PantographDesign& d, const std::vector<double>& x, pcs::PcsEvaluator& evaluator);

/// The optimiser's problem; it refers to `d`, which must outlive it.
Problem make_problem(const PantographDesign& d);

/// ±fraction bounds around the baseline (the default: ±50 %).
PantographVariable around_baseline(const pcs::LumpedPantograph& p, Quantity q, int mass, double fraction = 0.5);

}  // namespace panto::design
