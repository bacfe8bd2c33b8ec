// PcsSimulator's coupling step as a trial and a commit, and its saved state.
#include "pcs/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "pcs/pcs_case.h"
#include "tests/pcs/lagged_lift_load.h"

namespace panto::pcs {
namespace {

using test_loads::LaggedLift;

PcsCase table1_case(const std::string& extra = "") {
  Config c = Config::from_string(
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 300\nevaluation = 1\n" + extra,
      "case.toml");
  return PcsCase::from_config(c.root(), c);
}

// Exact equality of everything a step produces.
void expect_same_state(const PcsSimulator& a, const PcsSimulator& b, const std::string& where) {
  EXPECT_EQ(a.time_s(), b.time_s()) << where;
  EXPECT_TRUE(a.q() == b.q()) << where;
  EXPECT_TRUE(a.v() == b.v()) << where;
  EXPECT_TRUE(a.a() == b.a()) << where;
  EXPECT_TRUE(a.aero_N() == b.aero_N()) << where;
  EXPECT_EQ(a.contact_force_N(), b.contact_force_N()) << where;
  EXPECT_EQ(a.stiffness_N_per_m(), b.stiffness_N_per_m()) << where;
  EXPECT_EQ(a.wire_height_m(), b.wire_height_m()) << where;
  EXPECT_EQ(a.in_contact(), b.in_contact()) << where;
}

// Sinusoidal pan-head and strip loads, different in every step (N).
Eigen::VectorXd step_forces_N(int step) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(4);
  f(2) = 20 + 5 * std::sin(0.01 * step);
  f(3) = -15 + 3 * std::cos(0.013 * step);
  return f;
}

// A trial solved with other forces and then again with the step's own leaves no trace: two
// substeps per coupling step, over more than one resynchronisation of the catenary phasors
// (1024 Newmark steps), the result is advance()'s bit for bit.
TEST(PcsSimulator, RepeatedTrialsSolveTheStepAgainFromTheCommittedState) {
  const PcsCase pc = table1_case("substeps = 2\n");
  SettableAero aero_a(4), aero_b(4);
  PcsSimulator a(pc, aero_a), b(pc, aero_b);
  a.initialise();
  b.initialise();
  for (int n = 0; n < 700; ++n) {
    aero_a.set(step_forces_N(n));
    a.advance();
    const double t_n = b.time_s();
    aero_b.set(step_forces_N(n) * 3.0);  // a sub-iteration's guess, rejected
    b.step_trial();
    ASSERT_TRUE(b.has_trial());
    EXPECT_EQ(b.committed_time_s(), t_n);
    aero_b.set(step_forces_N(n));
    b.step_trial();
    b.commit_step();
    ASSERT_FALSE(b.has_trial());
    expect_same_state(a, b, "step " + std::to_string(n));
    if (HasFailure()) return;
  }
  EXPECT_EQ(a.time_s(), b.committed_time_s());
}

// The load model is committed once per accepted step, at its end, whatever the trials; each
// trial evaluates it once (at the start of the coupling step), as does initialise().
TEST(PcsSimulator, CommitsTheLoadOncePerAcceptedStep) {
  const PcsCase pc = table1_case();
  LaggedLift lift(2, 10.0, 20.0, 5e-3);
  PcsSimulator s(pc, lift);
  s.initialise();
  EXPECT_EQ(lift.evaluations(), 1);
  s.advance();
  // committed with the state at the end of the step: z₁ = Δt/τ (F0 − c ẏ(t₁))
  EXPECT_EQ(lift.lift_N(), pc.time_step_s / 5e-3 * (10.0 - 20.0 * s.v()(2)));
  for (int n = 1; n < 5; ++n) s.advance();
  EXPECT_EQ(lift.commits(), 5);
  for (int n = 0; n < 3; ++n) {
    const double z = lift.lift_N();
    for (int k = 0; k < 4; ++k) s.step_trial();
    EXPECT_EQ(lift.lift_N(), z) << "a trial moved the load's state";
    s.commit_step();
  }
  EXPECT_EQ(lift.commits(), 8);
  EXPECT_EQ(lift.evaluations(), 1 + 5 + 3 * 4);
  EXPECT_THROW(s.commit_step(), InternalError);  // nothing to commit
}

}  // namespace
}  // namespace panto::pcs
