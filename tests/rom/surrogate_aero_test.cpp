#include "rom/surrogate_aero.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"
#include "tests/rom/test_models.h"

namespace panto::rom {
namespace {

using Quantity = SurrogateInputBinding::Quantity;

// Table 1 pantograph: masses lower arm 0, upper frame 1, pan head 2, contact strip 3. The
// strip's lift acts on the strip, the support's on the pan head; the section stands for 1.2 m.
SurrogateAeroSettings binding(bool noise = false, std::uint64_t seed = 1) {
  SurrogateAeroSettings s;
  s.inputs = {{Quantity::kDisplacement, 3, -1}, {Quantity::kVelocity, 3, -1}};
  s.outputs = {{3, 1.2}, {2, 1.2}};
  s.noise = noise;
  s.seed = seed;
  return s;
}

Eigen::VectorXd strip_state(double value) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(3) = value;
  return x;
}

std::string state_bytes(const SurrogateAero& a) {
  std::stringstream s;
  a.save(s);
  return s.str();
}

TEST(SurrogateAero, ZeroInputGivesTheMean) {
  SurrogateAero aero(testing::two_body_model(), binding(), 4);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd f;
  for (int n = 1; n <= 50; ++n) {
    aero.commit(n * 1e-4, zero, zero);
    aero.forces(n * 1e-4, zero, zero, f);
    ASSERT_EQ(f.size(), 4);
    EXPECT_EQ(f(0), 0.0);
    EXPECT_EQ(f(1), 0.0);
    EXPECT_DOUBLE_EQ(f(2), 1.2 * 25.0);  // span × mean lift of the support
    EXPECT_DOUBLE_EQ(f(3), 1.2 * 40.0);
  }
  EXPECT_EQ(aero.sample_index(), 10);  // 50 steps of 0.1 ms = 10 samples of 0.5 ms
  const Eigen::VectorXd mean = aero.mean_forces(0, 1, 4);
  EXPECT_DOUBLE_EQ(mean(3), 48.0);
  EXPECT_DOUBLE_EQ(mean(2), 30.0);
}

// A step of the strip heave at t = 0+ (held by the pcs at every step after): at each sample
// instant the surrogate's output is the model's own free run on the sampled step, bit for bit
// (both go through ArxModel::step). The pcs step is Ts/5.
TEST(SurrogateAero, StepResponseMatchesTheModelsOwnSimulation) {
  const SurrogateModel m = testing::two_body_model();
  SurrogateAero aero(m, binding(), 4);
  const double h = 0.004, dt = 1e-4;
  const int samples = 60, lead = 2;  // two samples of zero input before the step: the rest history
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(lead + 1 + samples, 2);
  u.bottomRows(samples).col(0).setConstant(h / m.inputs[0].scale);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  for (std::size_t o = 0; o < 2; ++o) {
    const Eigen::VectorXd y = m.outputs[o].model.simulate(u, Eigen::VectorXd::Zero(lead));
    SurrogateAero a(m, binding(), 4);
    for (int n = 1; n <= 5 * samples; ++n) {
      a.commit(n * dt, strip_state(h), zero);
      if (n % 5 == 0) {
        const long k = a.sample_index();
        ASSERT_EQ(k, n / 5);
        const double expected = m.outputs[o].mean + m.outputs[o].scale * y(lead + k);
        ASSERT_EQ(a.held_outputs_N_per_m()(Eigen::Index(o)), expected) << "output " << o << " sample " << k;
      }
    }
  }
  // Between instants the held output is unchanged; the forces add the direct (velocity) term.
  aero.commit(dt, strip_state(h), zero);
  Eigen::VectorXd f0, f1;
  aero.forces(dt, strip_state(h), zero, f0);
  aero.forces(dt, strip_state(h), strip_state(0.05), f1);
  // b_{1,0} = −0.4 per unit of model input (0.1 m/s), output scale 5 N/m, span 1.2 m.
  EXPECT_NEAR(f1(3) - f0(3), 1.2 * 5 * (-0.4) * (0.05 / 0.1), 1e-12);
  // The support's velocity tap has no delay either: b = −0.2, output scale 3 N/m.
  EXPECT_NEAR(f1(2) - f0(2), 1.2 * 3 * (-0.2) * (0.05 / 0.1), 1e-12);
}

// With Ts not a multiple of the pcs step the inputs at the sample instants are interpolated
// between the commits around them: a ramp q = α t is sampled exactly (to round-off).
TEST(SurrogateAero, InputsAreInterpolatedToTheSampleInstants) {
  const SurrogateModel m = testing::two_body_model();
  SurrogateAero a(m, binding(), 4);
  const double alpha = 0.2, dt = 2e-4;  // Ts = 2.5 dt
  const int samples = 40, lead = 2;
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(lead + 1 + samples, 2);
  for (int k = 0; k <= samples; ++k) {
    u(lead + k, 0) = alpha * k * m.sample_time_s / m.inputs[0].scale;
    u(lead + k, 1) = k > 0 ? alpha / m.inputs[1].scale : 0.0;
  }
  const Eigen::VectorXd y = m.outputs[0].model.simulate(u, Eigen::VectorXd::Zero(lead));
  for (int n = 1; a.sample_index() < samples; ++n) {
    const long before = a.sample_index();
    a.commit(n * dt, strip_state(alpha * n * dt), strip_state(alpha));
    if (a.sample_index() != before) {
      ASSERT_NEAR(a.held_outputs_N_per_m()(0), m.outputs[0].mean + m.outputs[0].scale * y(lead + a.sample_index()), 1e-9)
          << a.sample_index();
    }
  }
}

// AeroLoad's contract: coupling trials evaluate as often as they like and move nothing; the
// one commit per step moves the history once (a sample when it crosses an instant).
TEST(SurrogateAero, EvaluationsDoNotAdvanceTheHistoryCommitDoesOnce) {
  SurrogateAero a(testing::two_body_model(), binding(true, 3), 4);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  for (int n = 1; n <= 7; ++n) a.commit(n * 1e-4, strip_state(0.001 * n), strip_state(0.01));
  const std::string before = state_bytes(a);
  Eigen::VectorXd first, again;
  a.forces(8e-4, strip_state(0.003), zero, first);
  for (int trial = 0; trial < 5; ++trial) a.forces(8e-4, strip_state(0.001 * trial), strip_state(0.2 * trial), again);
  a.forces(8e-4, strip_state(0.003), zero, again);
  EXPECT_EQ(first, again);
  EXPECT_EQ(state_bytes(a), before);
  EXPECT_EQ(a.sample_index(), 1);
  a.commit(8e-4, strip_state(0.003), zero);  // no instant in (0.7, 0.8] ms: nothing to step
  EXPECT_EQ(a.sample_index(), 1);
  a.commit(10e-4, strip_state(0.003), zero);  // crosses t_2 = 1 ms: one sample
  EXPECT_EQ(a.sample_index(), 2);
  EXPECT_NE(state_bytes(a), before);
}

TEST(SurrogateAero, BadBindingsNameTheField) {
  const SurrogateModel m = testing::two_body_model();
  auto msg = [&](SurrogateAeroSettings s) -> std::string {
    try {
      SurrogateAero(m, s, 4);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  SurrogateAeroSettings s = binding();
  s.inputs[0].mass = 4;
  EXPECT_EQ(msg(s), "surrogate.inputs[0].mass = 4: expected a mass index 0..3");
  s = binding();
  s.inputs[1].quantity = Quantity::kDisplacement;
  EXPECT_EQ(msg(s), "surrogate.inputs[1].quantity = displacement: model input 'strip_velocity' is in m/s, expected m");
  s = binding();
  s.outputs[1].span_m = 0;
  EXPECT_EQ(msg(s), "surrogate.outputs[1].span_m = 0: must be > 0");
  s = binding();
  s.outputs.pop_back();
  EXPECT_EQ(msg(s), "surrogate.outputs = 1 bindings: expected one per model output (2)");
}

pcs::PcsCase short_case() {
  Config c = Config::from_string(
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 300\nrun_in = 0.05\nevaluation = 0.25\n",
      "case.toml");
  return pcs::PcsCase::from_config(c.root(), c);
}

// Two pcs runs with the surrogate and the same seed are equal bit for bit; another seed gives
// another run.
TEST(SurrogateAero, SameSeedGivesBitIdenticalPcsRuns) {
  const pcs::PcsCase pc = short_case();
  auto run = [&](std::uint64_t seed) {
    SurrogateAero aero(testing::two_body_model(), binding(true, seed), 4);
    return pcs::run_pcs(pc, aero);
  };
  const pcs::PcsResult a = run(11), b = run(11), c = run(12);
  ASSERT_TRUE(a.failure.empty()) << a.failure;
  ASSERT_GT(a.contact_force_N.size(), 1000u);
  EXPECT_EQ(a.contact_force_N, b.contact_force_N);
  EXPECT_EQ(a.aero_N, b.aero_N);
  EXPECT_NE(a.aero_N[3], c.aero_N[3]);
  // Without noise the strip carries span × (40 N/m + 5 N/m × (G_x(1) x̄/0.01 m + G_v(1) v̄/0.1 m/s)),
  // with the model's static gains G_x(1) = 0.08/0.1 on the heave and G_v(1) = −0.4/0.1 on the
  // velocity, x̄ and v̄ the strip's means over the window (the pcs measures x from the working
  // position; the binding's origin is 0). A linear stable model's mean output is its static
  // gain times the mean input up to end effects of its memory (~10 of 1200 samples): 0.1 N.
  SurrogateAero quiet(testing::two_body_model(), binding(false), 4);
  const pcs::PcsResult d = pcs::run_pcs(pc, quiet);
  auto mean_of = [](const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); };
  auto expected = [&](const pcs::PcsResult& r) {
    return 1.2 * (40 + 5 * (0.8 * mean_of(r.x_m[3]) / 0.01 - 4.0 * mean_of(r.v_mps[3]) / 0.1));
  };
  EXPECT_NEAR(mean_of(d.aero_N[3]), expected(d), 0.1);
  // With noise the mean moves by the residual's mean over the window: σ of the strip's
  // residual is 1.2 m × 5 N/m × 0.95 = 5.7 N (AR(2) variance in closed form, 90.5 σ_w²) with a
  // correlation time of 1/(1 − r) ≈ 33 samples of the window's 1200: σ_mean ≈ 5.7/√36 ≈ 1 N.
  EXPECT_NEAR(mean_of(a.aero_N[3]), expected(a), 3.0);
}

// A simulator saved mid-run and loaded into a fresh one with a fresh surrogate of the same
// model and seed (constructed, never stepped) continues bit for bit.
TEST(SurrogateAero, SavedStateContinuesBitIdenticallyInPcs) {
  const pcs::PcsCase pc = short_case();
  SurrogateAero aero_a(testing::two_body_model(), binding(true, 5), 4);
  SurrogateAero aero_b(testing::two_body_model(), binding(true, 5), 4);
  pcs::PcsSimulator a(pc, aero_a), b(pc, aero_b);
  a.initialise();
  for (int n = 0; n < 737; ++n) a.advance();  // not on a sample instant: 737 = 147 × 5 + 2
  std::stringstream record;
  a.save(record);
  b.load(record);
  EXPECT_EQ(state_bytes(aero_a), state_bytes(aero_b));
  for (int n = 0; n < 800; ++n) {
    a.advance();
    b.advance();
    ASSERT_EQ(a.contact_force_N(), b.contact_force_N()) << n;
    ASSERT_TRUE(a.aero_N() == b.aero_N()) << n;
    ASSERT_TRUE(a.q() == b.q()) << n;
  }
  std::stringstream wrong("not a surrogate record at all");
  EXPECT_THROW(aero_b.load(wrong), std::runtime_error);
}

}  // namespace
}  // namespace panto::rom
