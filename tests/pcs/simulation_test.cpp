// PcsSimulator's coupling step as a trial and a commit, and its saved state.
#include "pcs/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/csv.h"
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

// A table of strip and pan-head loads over 0.05 s, repeated (the CFD section loads of a run).
TableAero section_table() {
  CsvTable t;
  std::vector<double> time, strip, head;
  for (int i = 0; i <= 50; ++i) {
    time.push_back(1e-3 * i);
    strip.push_back(-15 + 4 * std::sin(0.4 * i));
    head.push_back(20 + 6 * std::cos(0.3 * i));
  }
  t.add_column("time_s", time);
  t.add_column("strip_N", strip);
  t.add_column("head_N", head);
  return TableAero(t, "time_s", {"", "", "head_N", "strip_N"}, 1.0, 0.0, true, "section table");
}

// Runs `a` for `before` steps, saves it, runs it `after` more; a fresh simulator of the same
// case loaded from the save (never initialised) runs `after` steps with every output equal.
void expect_continues_bit_identically(const PcsCase& pc, AeroLoad& aero_a, AeroLoad& aero_b, int before, int after) {
  PcsSimulator a(pc, aero_a), b(pc, aero_b);
  a.initialise();
  for (int n = 0; n < before; ++n) a.advance();
  std::stringstream record;
  a.save(record);
  b.load(record);
  EXPECT_EQ(b.uplift_N(), a.uplift_N());
  expect_same_state(a, b, "after load");
  for (int n = 0; n < after; ++n) {
    a.advance();
    b.advance();
    expect_same_state(a, b, "step " + std::to_string(n) + " after load");
    if (::testing::Test::HasFailure()) return;
  }
}

// Over 1500 + 1500 steps: the save falls between two resynchronisations of the catenary
// phasors (every 1024 steps), whose round-off the record must carry, and the table wraps.
TEST(PcsSimulator, SavedStateContinuesBitIdentically) {
  const PcsCase pc = table1_case();
  TableAero table_a = section_table(), table_b = section_table();
  expect_continues_bit_identically(pc, table_a, table_b, 1500, 1500);

  // with the quasi-steady frame lift on top of the table, as the en50367 study runs
  const PcsCase framed = table1_case("[frame_aero]\nmodel = \"quasi_steady\"\n");
  auto frame_a = framed.make_frame_aero(table_a), frame_b = framed.make_frame_aero(table_b);
  expect_continues_bit_identically(framed, *frame_a, *frame_b, 1500, 1500);
}

// The lag of a stateful load model is in the record: the loaded one goes on from the saved
// lift, not from zero.
TEST(PcsSimulator, SavedStateCarriesTheLoadModelsHistory) {
  const PcsCase pc = table1_case();
  LaggedLift lift_a(2, 10.0, 20.0, 5e-3), lift_b(2, 10.0, 20.0, 5e-3);
  expect_continues_bit_identically(pc, lift_a, lift_b, 1500, 1500);
  EXPECT_EQ(lift_a.lift_N(), lift_b.lift_N());
  EXPECT_NE(lift_b.lift_N(), 0.0);
}

// A pending trial is not saved: the record is the committed state's.
TEST(PcsSimulator, SaveDuringATrialWritesTheCommittedState) {
  const PcsCase pc = table1_case();
  SettableAero aero(4);
  PcsSimulator s(pc, aero);
  s.initialise();
  for (int n = 0; n < 10; ++n) s.advance();
  std::ostringstream before, during;
  s.save(before);
  s.step_trial();
  s.save(during);
  EXPECT_EQ(before.str(), during.str());
}

void expect_refused(PcsSimulator& s, const std::string& record, const std::string& message) {
  std::istringstream in(record);
  try {
    s.load(in);
    FAIL() << "accepted a record that should say \"" << message << "\"";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

// pcs::evaluate is run_pcs's loop and statistics without the histories: every number it
// returns is the same key of run_pcs's result, bit for bit, also with a load that has a history.
TEST(PcsEvaluate, EqualsTheRunsContactStatisticsBitForBit) {
  const PcsCase pc = table1_case();
  LaggedLift a(2, 10.0, 20.0, 5e-3), b(2, 10.0, 20.0, 5e-3), c(2, 10.0, 20.0, 5e-3);
  const PcsResult r = run_pcs(pc, a);
  PcsEvaluator evaluator;
  for (LaggedLift* load : {&b, &c}) {  // twice: the evaluator's kept buffers change nothing
    const PcsEvaluation e = evaluator.evaluate(pc, *load);
    ASSERT_TRUE(e.failure.empty()) << e.failure;
    EXPECT_EQ(e.steps, r.steps);
    for (const auto& [x, y] : {std::pair{e.raw, r.raw}, std::pair{e.filtered, r.filtered}}) {
      EXPECT_EQ(x.mean_N, y.mean_N);
      EXPECT_EQ(x.std_N, y.std_N);
      EXPECT_EQ(x.max_N, y.max_N);
      EXPECT_EQ(x.min_N, y.min_N);
      EXPECT_EQ(x.loss_of_contact_percent, y.loss_of_contact_percent);
      EXPECT_EQ(x.longest_loss_ms, y.longest_loss_ms);
    }
    EXPECT_EQ(e.amplitude_mm, r.amplitude_mm);
    EXPECT_EQ(e.uplift_max_mm, r.uplift_max_mm);
    EXPECT_EQ(e.uplift_N, r.uplift_N);
    EXPECT_EQ(e.en.to_json(), r.en.to_json());
    EXPECT_EQ(e.en_raw.to_json(), r.en_raw.to_json());
  }
}

TEST(PcsSimulator, RefusesARecordThatIsNotItsState) {
  const PcsCase pc = table1_case();
  LaggedLift lift(2, 10.0, 20.0, 5e-3);
  PcsSimulator s(pc, lift);
  s.initialise();
  for (int n = 0; n < 10; ++n) s.advance();
  std::ostringstream out;
  s.save(out);
  const std::string good = out.str();

  PcsSimulator fresh(pc, lift);
  // cut anywhere: truncated (at 0 bytes there is no record at all)
  for (std::size_t len = 0; len < good.size(); ++len) {
    std::istringstream in(good.substr(0, len));
    EXPECT_THROW(fresh.load(in), std::runtime_error) << "cut at " << len << " of " << good.size();
  }
  expect_refused(fresh, good.substr(0, 40), "truncated");
  expect_refused(fresh, std::string(good.size(), 'x'), "not a pcs simulator state record");
  std::string other_version = good;
  other_version[8] = 2;  // the version word follows the 8 bytes of magic
  expect_refused(fresh, other_version, "version 2");

  const PcsCase finer = table1_case("time_step_s = 5e-5\n");
  PcsSimulator other_case(finer, lift);
  expect_refused(other_case, good, "another case");

  // the load model's part read by another load model: SettableAero takes the lag's lift for
  // its vector's length, and the lag leaves most of SettableAero's forces over
  SettableAero settable(4);
  PcsSimulator with_settable(pc, settable);
  expect_refused(with_settable, good, "another model");
  std::ostringstream settable_record;
  with_settable.initialise();
  with_settable.save(settable_record);
  expect_refused(fresh, settable_record.str(), "unread");

  std::istringstream in(good);
  fresh.load(in);  // and the good record still loads
  expect_same_state(s, fresh, "loaded");
}

}  // namespace
}  // namespace panto::pcs
