#include "design/pantograph_problem.h"

#include <gtest/gtest.h>

#include "core/config.h"
#include "core/error.h"
#include "design/design_case.h"
#include "pcs/simulation.h"

namespace panto::design {
namespace {

const std::string kTable2 = std::string(PANTO_SOURCE_DIR) + "/studies/pombo2012_table2/case.toml";

pcs::PcsCase table2_case() {
  Config config = Config::from_file(kTable2);
  return pcs::PcsCase::from_config(config.root(), config);
}

// The objective is pcs::evaluate's statistics of the run that run_pcs makes, so at the Table 2
// pan-head masses (studies/pombo2012_table2, no aerodynamics) it equals run_pcs's σ bit for bit.
TEST(PantographProblem, ObjectiveAtTheTable2MassesIsRunPcsSigma) {
  const pcs::PcsCase base = table2_case();
  PantographDesign d;
  d.cases = {base};
  d.weights = {1};
  d.objective = ObjectiveKind::kStd;
  const int head = base.pantograph.top();
  ASSERT_EQ(base.pantograph.names[std::size_t(head)], "pan_head");
  d.variables = {around_baseline(base.pantograph, Quantity::kMass, head)};
  pcs::PcsEvaluator evaluator;
  for (double m : {6.5, 7.5, 8.5, 9.5}) {
    pcs::PcsCase c = base;
    c.pantograph.mass_kg[std::size_t(head)] = m;
    pcs::NoAero none;
    const pcs::PcsResult r = pcs::run_pcs(c, none);
    d.force = ForceKind::kFiltered;
    const Evaluation e = evaluate(d, {m}, evaluator);
    ASSERT_TRUE(e.failure.empty()) << e.failure;
    EXPECT_EQ(e.objective, r.filtered.std_N) << m;
    d.force = ForceKind::kRaw;
    EXPECT_EQ(evaluate(d, {m}, evaluator).objective, r.raw.std_N) << m;
    // constraints in normalised form, from the same statistics
    EXPECT_EQ(e.constraints[0], r.filtered.max_N / 350 - 1);
    EXPECT_EQ(e.constraints[1], -r.filtered.stat_min_N / r.en.target_mean_N);
    EXPECT_EQ(e.constraints[2], r.amplitude_mm / 80 - 1);
  }
}

TEST(PantographProblem, OptimumNeverWorseThanTheBaselineAndFeasible) {
  Config config = Config::from_string(R"(
[case]
kind = "optimise"
[pantograph]
preset = "pombo2012"
[catenary]
k0_from = "midspan_string"
messenger_tension_N = 16000
span_m = 54
dropper_spacing_m = 6.75
wire_density_kg_per_m = 1.33
wire_tension_N = 20000
[run]
speed_kmh = 300
window_unit = "span"
run_in = 1
evaluation = 3
[design]
global_maxeval = 30
local_maxeval = 30
[[design.variable]]
mass = "pan_head"
[[design.variable]]
mass = "pan_head"
quantity = "stiffness"
)",
                                      "optimise.toml");
  const DesignCase dc = DesignCase::from_config(config.root(), config);
  ASSERT_EQ(dc.problem.variables.size(), 2u);
  const Problem p = make_problem(dc.problem);
  EXPECT_EQ(p.variables[0].name, "pan_head.mass_kg");
  EXPECT_EQ(p.variables[0].initial, 7.5);
  EXPECT_EQ(p.variables[0].lower, 3.75);
  EXPECT_EQ(p.variables[1].name, "pan_head.stiffness_N_per_m");
  EXPECT_EQ(p.constraint_names, (std::vector<std::string>{"max_force@300kmh", "stat_min@300kmh", "amplitude@300kmh"}));
  const OptimiserResult r = optimise(p, dc.settings);
  ASSERT_TRUE(r.baseline.failure.empty()) << r.baseline.failure;
  ASSERT_TRUE(r.baseline.feasible);
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.objective, r.baseline.objective);
  for (double g : r.history[std::size_t(r.best_index)].constraints) EXPECT_LE(g, dc.settings.constraint_tol);
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    EXPECT_GE(r.x[i], p.variables[i].lower);
    EXPECT_LE(r.x[i], p.variables[i].upper);
  }
  // common random numbers and a deterministic driver: the same optimum again
  EXPECT_EQ(optimise(p, dc.settings).x, r.x);
}

std::string read_error(const std::string& design) {
  Config config = Config::from_string("[case]\nkind = \"optimise\"\n[pantograph]\npreset = \"li2025_table1\"\n" + design,
                                      "bad.toml");
  try {
    DesignCase::from_config(config.root(), config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DesignCase, BadCasesGiveOneClearLine) {
  // the reader's messages start with the file position ("bad.toml:7:8: ")
  EXPECT_NE(read_error("[design]\n[[design.variable]]\nmass = \"bogie\"\n")
                .find("design.variable[0].mass = \"bogie\": one of the pantograph's masses: \"lower_arm\", "
                      "\"upper_frame\", \"pan_head\", \"contact_strip\""),
            std::string::npos);
  const std::string reversed = read_error("[design]\n[[design.variable]]\nmass = \"pan_head\"\nlower = 9\nupper = 6\n");
  EXPECT_NE(reversed.find("design.variable[0].lower"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("lower must be < upper"), std::string::npos) << reversed;
  const std::string algorithm = read_error("[design]\nglobal = \"genetic\"\n");
  EXPECT_NE(algorithm.find("design.global = \"genetic\""), std::string::npos) << algorithm;
  EXPECT_EQ(read_error("[design]\nglobal_maxeval = 0\n"),
            "design.global_maxeval = 0: the global stage needs a budget: global_maxeval > 0 or global_maxtime_s > 0");
  EXPECT_EQ(read_error("[design]\nlocal = \"bobyqa\"\n").find("design.local = \"bobyqa\""), 0u);
  const std::string constraint = read_error("[design]\nconstraints = [\"max_force\", \"loss\"]\n");
  EXPECT_NE(constraint.find("design.constraints[1]"), std::string::npos) << constraint;
  for (const std::string& m : {reversed, algorithm, constraint}) EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

}  // namespace
}  // namespace panto::design
