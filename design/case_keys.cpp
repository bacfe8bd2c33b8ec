// The [design] keys (core/case_keys.h).
#include "design/case_keys.h"

#include "design/optimiser.h"
#include "design/pantograph_problem.h"

namespace panto::design {

const std::vector<KeySpec>& case_keys() {
  using K = KeySpec;
  const OptimiserSettings d;
  static const std::vector<KeySpec> keys = [&] {
    std::vector<KeySpec> k = {
        K::table("design").doc(
            "A design optimisation ([case] kind = \"optimise\") of the pantograph of the pcs sections: NLopt, a global "
            "stage then a local polish (issue 22)."),
        K::choice<ObjectiveKind>("design.objective")
            .def(ObjectiveKind::kStdOverMean)
            .doc("what is minimised: \"std_over_mean\", the contact force's sigma / mean; \"std_N\", its sigma")
            .source("issue 22"),
        K::choice<ForceKind>("design.force")
            .def(ForceKind::kFiltered)
            .doc("the contact force the objective and the constraints read: \"filtered\" (0-lowpass_Hz, as EN 50367 "
                 "judges) or \"raw\"")
            .source("EN 50317"),
        K::numbers("design.speeds_kmh", "km/h")
            .optional("run.speed_kmh alone")
            .in(Range::positive())
            .doc("the speeds the objective is weighted over (each a whole run; the constraints hold at each)")
            .source("the case"),
        K::numbers("design.weights")
            .optional("equal weights")
            .in(Range::positive())
            .doc("the objective's weight of each speed of speeds_kmh (normalised by their sum)")
            .source("the case"),
        K::strings("design.constraints")
            .def(std::vector<std::string>{"max_force", "stat_min", "amplitude"})
            .doc("the EN 50367 constraints held: \"max_force\" (F_max < max_force_N), \"stat_min\" (F_m - 3 sigma >= 0), "
                 "\"amplitude\" (contact-point amplitude < max_amplitude_mm); [] for none")
            .source("EN 50367"),
        K::number("design.max_force_N", "N")
            .def(350.0)
            .in(Range::positive())
            .doc("the limit of constraint max_force")
            .source("EN 50367"),
        K::number("design.max_amplitude_mm", "mm")
            .def(80.0)
            .in(Range::positive())
            .doc("the limit of constraint amplitude")
            .source("EN 50367"),
        K::number("design.bound_fraction")
            .def(0.5)
            .in({0, 1, true, true})
            .doc("a variable's default bounds: its baseline value times (1 -+ bound_fraction)")
            .source("issue 22 (+-50 %)"),
        K::tables("design.variable")
            .doc("one free parameter of the pantograph per table; none: the pan head's and the contact strip's "
                 "masses and springs"),
        K::choice<Quantity>("design.variable[].quantity")
            .def(Quantity::kMass)
            .doc("the mass of `mass`, or the stiffness or damping of the spring and damper below it (K_i, c_i)")
            .source("the case"),
        K::string("design.variable[].mass")
            .required()
            .doc("the mass, by its name in the pantograph (e.g. \"pan_head\", \"contact_strip\")")
            .source("the case"),
        K::number("design.variable[].lower")
            .optional("baseline x (1 - bound_fraction)")
            .doc("lower bound, in the quantity's unit (kg, N/m, N s/m)")
            .source("the case"),
        K::number("design.variable[].upper")
            .optional("baseline x (1 + bound_fraction)")
            .doc("upper bound, in the quantity's unit")
            .source("the case"),
        K::choice<GlobalAlgorithm>("design.global")
            .def(d.global)
            .doc("the global stage: NLopt GN_DIRECT_L, GN_CRS2_LM, G_MLSL_LDS (with BOBYQA), or none")
            .source("NLopt"),
        K::integer("design.global_maxeval")
            .def(d.global_maxeval)
            .in(0, 100000000)
            .doc("the global stage's budget of evaluations (0: none, then global_maxtime_s bounds it)")
            .source("convention"),
        K::number("design.global_maxtime_s", "s")
            .def(d.global_maxtime_s)
            .in(Range::non_negative())
            .doc("the global stage's wall-time budget (0: none)")
            .source("convention"),
        K::choice<LocalAlgorithm>("design.local")
            .def(d.local)
            .doc("the local polish from the global stage's best point: \"auto\" (BOBYQA without constraints, COBYLA "
                 "with), \"bobyqa\", \"cobyla\", \"none\"")
            .source("NLopt"),
        K::integer("design.local_maxeval")
            .def(d.local_maxeval)
            .in(0, 100000000)
            .doc("the local stage's budget of evaluations (0: none, then local_maxtime_s bounds it)")
            .source("convention"),
        K::number("design.local_maxtime_s", "s")
            .def(d.local_maxtime_s)
            .in(Range::non_negative())
            .doc("the local stage's wall-time budget (0: none)")
            .source("convention"),
        K::number("design.xtol")
            .def(d.xtol)
            .in(Range::positive())
            .doc("the local stage stops when a step changes every variable by less than xtol of its range")
            .source("convention"),
        K::number("design.ftol_rel")
            .def(d.ftol_rel)
            .in(Range::non_negative())
            .doc("the local stage stops when a step changes the objective by less than ftol_rel of it (0: never)")
            .source("convention"),
        K::number("design.initial_step")
            .def(d.initial_step)
            .in({0, 1, true, false})
            .doc("the local stage's first step, a fraction of each variable's range")
            .source("convention"),
        K::number("design.constraint_tol")
            .def(d.constraint_tol)
            .in(Range::non_negative())
            .doc("a normalised constraint g = value / limit - 1 <= constraint_tol counts as met")
            .source("convention"),
        K::number("design.penalty")
            .def(d.penalty)
            .in(Range::non_negative())
            .doc("the global stage minimises objective + penalty x sum max(0, g)^2 (its algorithms take no constraints)")
            .source("convention"),
        K::integer("design.seed")
            .def(1)
            .in(0, 2147483647)
            .doc("NLopt's random seed (CRS2, MLSL): the same seed, the same optimisation")
            .source("convention"),
        K::number("design.sensitivity_step")
            .def(0.01)
            .in({0, 0.5, true, false})
            .doc("the relative step of the central differences of the objective at the optimum (the sensitivity)")
            .source("convention"),
    };
    for (KeySpec& s : k) s.case_kinds = kOptimiseCases;
    return k;
  }();
  return keys;
}

}  // namespace panto::design
