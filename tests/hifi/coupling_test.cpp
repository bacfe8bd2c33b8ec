#include "hifi/coupling/coupling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "core/units.h"
#include "pcs/aero_load.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"
#include "tests/pcs/lagged_lift_load.h"

namespace panto::hifi {
namespace {

// Chang 2010 (REFERENCE.md §2.4): 9.78 kg, 775 N/m, 3 N·s/m over 0.914 m; D = 0.0889 m in water.
constexpr double kChangMass_kg = 9.78, kChangStiffness_N_per_m = 775, kChangDamping_Ns_per_m = 3;
constexpr double kChangLength_m = 0.914, kChangDiameter_m = 0.0889, kWaterDensity_kg_per_m3 = 1000;

SpringMassDamperConfig chang2010(double dt_s) {
  SpringMassDamperConfig c = SpringMassDamperConfig::from_body(
      kChangMass_kg, kChangStiffness_N_per_m, kChangDamping_Ns_per_m, kChangLength_m);
  c.time_step_s = dt_s;
  return c;
}

// ---------------------------------------------------------------------------------------------

TEST(SpringMassDamper, ChangCaseParametersPerUnitLength) {
  const SpringMassDamperConfig c = chang2010(0.01);
  // Hand-derived: 9.78/0.914, 775/0.914, 3/0.914.
  EXPECT_NEAR(c.mass_kg_per_m, 10.700218818380742, 1e-12);
  EXPECT_NEAR(c.stiffness_N_per_m2.y(), 847.9212253829321, 1e-10);
  EXPECT_NEAR(c.damping_Ns_per_m2.y(), 3.282275711159737, 1e-12);
  // In vacuum: f_n = √(775/9.78)/2π = 1.41678 Hz, ζ = 3/(2√(775·9.78)) = 0.017229.
  EXPECT_NEAR(c.natural_frequency_Hz(1), 1.416777187943247, 1e-12);
  EXPECT_NEAR(c.damping_ratio(1), 0.01722943279515914, 1e-14);
  // In water with C_a = 1: m_a = ρπD²/4 = 6.2072 kg/m, m* = m/m_a = 1.7238 (REFERENCE: ≈ 1.72),
  // f_n = 1.12709 Hz (REFERENCE: 1.12 Hz), ζ = 0.013707.
  const double ma = kWaterDensity_kg_per_m3 * kPi * kChangDiameter_m * kChangDiameter_m / 4;
  EXPECT_NEAR(ma, 6.207166618944347, 1e-12);
  EXPECT_NEAR(c.mass_kg_per_m / ma, 1.723849136854736, 1e-12);
  EXPECT_NEAR(c.natural_frequency_Hz(1, ma), 1.1270927555521448, 1e-12);
  EXPECT_NEAR(c.damping_ratio(1, ma), 0.01370657930615572, 1e-14);
}

TEST(SpringMassDamper, UndampedFreeMotionConservesEnergyToRoundOff) {
  SpringMassDamperConfig c;
  c.free = {true, true};
  c.mass_kg_per_m = 2;
  c.stiffness_N_per_m2 = {500, 800};
  c.initial_displacement_m = {0.01, 0.02};
  c.initial_velocity_mps = {0.1, -0.2};
  c.time_step_s = 1e-3;
  SpringMassDamper s(c);
  const double e0 = s.energy_J_per_m();
  const SectionForces zero{Eigen::Vector2d::Zero()};
  for (int i = 0; i < 20000; ++i) {
    s.advance(zero);
    s.commit();
  }
  // Average acceleration conserves ½mv² + ½kx² of the free undamped motion exactly.
  EXPECT_NEAR(s.energy_J_per_m() / e0, 1.0, 1e-12);
  EXPECT_NEAR(s.time_s(), 20.0, 1e-9);
}

TEST(SpringMassDamper, EnergyChangeEqualsWorkOfForcesPerStep) {
  // With β = ¼, γ = ½: E^{n+1} − Eⁿ = (x^{n+1} − xⁿ)·(f̄ − c v̄), bars the means of n and n+1.
  SpringMassDamperConfig c = chang2010(0.01);
  c.free = {true, true};
  SpringMassDamper s(c);
  double worst = 0, scale = 0;
  for (int n = 0; n < 500; ++n) {
    const double t = (n + 1) * c.time_step_s;
    const Eigen::Vector2d f(3 * std::sin(2 * kPi * 2.8 * t), 10 * std::sin(2 * kPi * 1.4 * t));
    const ComponentMotion before = s.motion()[0];
    const Eigen::Vector2d f_before = s.committed_forces_N_per_m()[0];
    const double e_before = s.energy_J_per_m();
    s.advance({f});
    s.commit();
    const ComponentMotion& after = s.motion()[0];
    const Eigen::Vector2d dx = after.displacement_m - before.displacement_m;
    const Eigen::Vector2d v_mean = 0.5 * (after.velocity_mps + before.velocity_mps);
    const double work = dx.dot(0.5 * (f + f_before) - c.damping_Ns_per_m2.cwiseProduct(v_mean));
    worst = std::max(worst, std::abs(s.energy_J_per_m() - e_before - work));
    scale = std::max(scale, s.energy_J_per_m());
  }
  EXPECT_LT(worst, 1e-13 * scale) << worst << " of " << scale;
}

// Free decay from x0: measured damped frequency (upward zero crossings) and ζ (logarithmic
// decrement of successive maxima) against f_d = f_n √(1 − ζ²) and ζ of the parameters.
TEST(SpringMassDamper, FreeDecayFrequencyAndDampingRatioMatchAnalytic) {
  SpringMassDamperConfig c = chang2010(1e-3);
  c.initial_displacement_m = {0, 0.05};
  SpringMassDamper s(c);
  std::vector<double> crossings, peaks;
  double y_prev = s.motion()[0].displacement_m.y(), v_prev = s.motion()[0].velocity_mps.y();
  for (int n = 0; n < 12000; ++n) {
    s.advance({Eigen::Vector2d::Zero()});
    s.commit();
    const double y = s.motion()[0].displacement_m.y(), v = s.motion()[0].velocity_mps.y();
    if (y_prev < 0 && y >= 0) crossings.push_back(s.time_s() - c.time_step_s * y / (y - y_prev));
    // A maximum between samples: fit the parabola through the velocity sign change.
    if (v_prev > 0 && v <= 0) {
      const double a = s.motion()[0].acceleration_mps2.y();
      const double tau = v / a;  // time since the peak (v falls at rate a)
      peaks.push_back(y - v * tau + 0.5 * a * tau * tau);
    }
    y_prev = y;
    v_prev = v;
  }
  ASSERT_GE(crossings.size(), 10u);
  ASSERT_GE(peaks.size(), 10u);
  const int cycles = int(crossings.size()) - 1;
  const double f_measured = cycles / (crossings.back() - crossings.front());
  const double delta = std::log(peaks.front() / peaks.back()) / double(peaks.size() - 1);
  const double zeta_measured = delta / std::sqrt(4 * kPi * kPi + delta * delta);
  // f_d = 1.416777 · √(1 − 0.0172294²) = 1.416567 Hz (hand-derived from the Chang values).
  const double f_d = 1.4165668848044208;
  // Average acceleration lengthens the period by (ωΔt)²/12 = 6.6e-6 at Δt = 1 ms.
  EXPECT_NEAR(f_measured / f_d, 1.0, 2e-5) << f_measured;
  EXPECT_NEAR(zeta_measured / 0.01722943279515914, 1.0, 1e-4) << zeta_measured;
  std::printf("free decay: f_d %.7f Hz (analytic %.7f), zeta %.7f (analytic %.7f)\n", f_measured, f_d,
              zeta_measured, 0.01722943279515914);
}

double analytic_free_decay(double m, double c, double k, double x0, double v0, double t) {
  const double wn = std::sqrt(k / m), z = c / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - z * z);
  return std::exp(-z * wn * t) * (x0 * std::cos(wd * t) + (v0 + z * wn * x0) / wd * std::sin(wd * t));
}

double error_at_2s(double dt) {
  SpringMassDamperConfig c = chang2010(dt);
  c.damping_Ns_per_m2 *= 20;  // ζ = 0.34: a decay the error does not hide in
  c.initial_displacement_m = {0, 0.02};
  c.initial_velocity_mps = {0, 0.3};
  SpringMassDamper s(c);
  const int n = int(std::lround(2.0 / dt));
  for (int i = 0; i < n; ++i) {
    s.advance({Eigen::Vector2d::Zero()});
    s.commit();
  }
  return std::abs(s.motion()[0].displacement_m.y() -
                  analytic_free_decay(c.mass_kg_per_m, c.damping_Ns_per_m2.y(), c.stiffness_N_per_m2.y(),
                                      0.02, 0.3, 2.0));
}

TEST(SpringMassDamper, SecondOrderInTime) {
  const double e1 = error_at_2s(0.02), e2 = error_at_2s(0.01), e3 = error_at_2s(0.005);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  std::printf("order: errors %.3e %.3e %.3e, observed orders %.3f %.3f\n", e1, e2, e3, p1, p2);
  EXPECT_NEAR(p1, 2.0, 0.1);
  EXPECT_NEAR(p2, 2.0, 0.05);
}

TEST(SpringMassDamper, AdvanceRepeatsTheStepUntilCommit) {
  SpringMassDamperConfig c = chang2010(0.01);
  SpringMassDamper s(c);
  s.advance({Eigen::Vector2d(0, 5)});
  const ComponentMotion first = s.trial_motion()[0];
  s.advance({Eigen::Vector2d(0, -7)});
  EXPECT_NE(s.trial_motion()[0].displacement_m.y(), first.displacement_m.y());
  s.advance({Eigen::Vector2d(0, 5)});
  EXPECT_EQ(s.trial_motion()[0].displacement_m, first.displacement_m);
  EXPECT_EQ(s.trial_motion()[0].velocity_mps, first.velocity_mps);
  EXPECT_EQ(s.motion()[0].displacement_m.y(), 0.0);  // tⁿ untouched
  EXPECT_EQ(s.time_s(), 0.0);
  s.commit();
  EXPECT_EQ(s.motion()[0].displacement_m, first.displacement_m);
  EXPECT_EQ(s.time_s(), 0.01);
  EXPECT_EQ(s.motion()[0].displacement_m.x(), 0.0);  // x is held
  EXPECT_THROW(s.commit(), InternalError);
}

TEST(SpringMassDamper, RejectsBadInput) {
  SpringMassDamperConfig c;
  c.mass_kg_per_m = -1;
  try {
    SpringMassDamper s(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "structure.body.mass_kg_per_m = -1: must be > 0");
  }
  SpringMassDamper s(chang2010(0.01));
  EXPECT_THROW(s.advance({}), InputError);
  EXPECT_THROW(s.advance({Eigen::Vector2d(0, std::nan(""))}), InputError);
}

TEST(SpringMassDamper, ReadsItsConfigSection) {
  Config cfg = Config::from_string(
      "[structure]\nname = \"cylinder\"\ndofs = [\"x\", \"y\"]\nmass_kg_per_m = 10.7\n"
      "stiffness_N_per_m2 = [847.9, 847.9]\ndamping_Ns_per_m2 = [3.28, 3.28]\n",
      "case.toml");
  const auto c = SpringMassDamperConfig::from_config(cfg.root().section("structure"), 0.01);
  EXPECT_EQ(c.name, "cylinder");
  EXPECT_TRUE(c.free[0] && c.free[1]);
  EXPECT_EQ(c.stiffness_N_per_m2.x(), 847.9);
  Config bad = Config::from_string("[structure]\ndofs = [\"z\"]\nmass_kg_per_m = 1\nstiffness_N_per_m2 = [1, 1]\n");
  EXPECT_THROW(SpringMassDamperConfig::from_config(bad.root().section("structure"), 0.01), InputError);
}

// ---------------------------------------------------------------------------------------------
// The added-mass model problem: a section of mass m in a fluid that pushes back with
// F = −m_a ÿ + F_ext(t) (potential-flow added mass). Monolithically (m + m_a) ÿ + c ẏ + k y =
// F_ext; partitioned, the force depends on the acceleration the flow solver is given. The
// fixed-point map y ↦ ỹ has slope −m_a/(m + γΔt c + βΔt² k) ≈ −m_a/m: plain iteration and the
// explicit (one pass) scheme fail for m_a/m > 1.

struct AddedMassRun {
  std::vector<double> y_m;
  double mean_iterations = 0;
  int unconverged_steps = 0;
  double max_final_residual_m = 0;
  bool finite = true;
};

constexpr double kForcing_Hz = 1.1;
constexpr double kForcing_N_per_m = 10;

Eigen::Vector2d external_force(double t_s, bool x_too) {
  return {x_too ? 0.3 * kForcing_N_per_m * std::sin(2 * kPi * 2 * kForcing_Hz * t_s) : 0.0,
          kForcing_N_per_m * std::sin(2 * kPi * kForcing_Hz * t_s)};
}

SpringMassDamperConfig model_structure(bool two_dof) {
  SpringMassDamperConfig c = chang2010(0.01);  // the paper's Δt for the VIV case
  if (two_dof) {
    c.free = {true, true};
    c.stiffness_N_per_m2.x() *= 2;  // in-line mode an octave higher than the cross-flow one
  }
  return c;
}

AddedMassRun run_partitioned(double ratio, CouplingConfig cc, bool two_dof = false, int steps = 1000) {
  const SpringMassDamperConfig c = model_structure(two_dof);
  const double ma = ratio * c.mass_kg_per_m;
  SpringMassDamper s(c);
  AitkenRelaxation aitken(cc);
  AddedMassRun out;
  long iterations = 0;
  for (int n = 0; n < steps; ++n) {
    const double t_next = s.time_s() + s.step_s();
    const FlowStep flow = [&](const Motions& m, int) {
      return SectionForces{-ma * m[0].acceleration_mps2 + external_force(t_next, two_dof)};
    };
    const CouplingStepSummary r = coupled_step(s, flow, aitken);
    iterations += r.iterations;
    out.unconverged_steps += r.converged ? 0 : 1;
    out.max_final_residual_m = std::max(out.max_final_residual_m, r.final_residual_m());
    out.y_m.push_back(s.motion()[0].displacement_m.y());
    if (!s.motion()[0].displacement_m.allFinite() || std::abs(out.y_m.back()) > 1e6) {
      out.finite = false;
      break;
    }
  }
  out.mean_iterations = double(iterations) / double(out.y_m.size());
  return out;
}

std::vector<double> run_monolithic(double ratio, bool two_dof = false, int steps = 1000) {
  SpringMassDamperConfig c = model_structure(two_dof);
  c.mass_kg_per_m *= 1 + ratio;
  SpringMassDamper s(c);
  std::vector<double> y;
  for (int n = 0; n < steps; ++n) {
    s.advance({external_force(s.time_s() + s.step_s(), two_dof)});
    s.commit();
    y.push_back(s.motion()[0].displacement_m.y());
  }
  return y;
}

double relative_error(const std::vector<double>& a, const std::vector<double>& ref) {
  double e = 0, scale = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    e = std::max(e, std::abs(a[i] - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return e / scale;
}

CouplingConfig explicit_coupling() {
  CouplingConfig c;
  c.max_iterations = 1;
  return c;
}

CouplingConfig strong_coupling() {
  CouplingConfig c;
  c.max_iterations = 50;
  c.tolerance_m = 1e-13;  // amplitude ≈ 1 cm: 1e-11 relative
  c.relative_tolerance = 0;
  return c;
}

TEST(AitkenRelaxation, ExplicitCouplingDivergesAtHighAddedMassWhileAitkenMatchesMonolithic) {
  const double ratio = 1.7;
  const std::vector<double> mono = run_monolithic(ratio);
  const AddedMassRun expl = run_partitioned(ratio, explicit_coupling());
  EXPECT_FALSE(expl.finite) << "explicit coupling stayed bounded over " << expl.y_m.size() << " steps";
  const AddedMassRun strong = run_partitioned(ratio, strong_coupling());
  ASSERT_TRUE(strong.finite);
  EXPECT_EQ(strong.unconverged_steps, 0);
  const double err = relative_error(strong.y_m, mono);
  // One eigenvalue: the secant ω is exact after one update (3 flow solves), and later steps
  // start from it (2 flow solves; measured mean 2.001).
  EXPECT_LT(err, 1e-9);
  EXPECT_LT(strong.mean_iterations, 2.01);
  std::printf("m_a/m = %.1f: explicit diverged after %zu steps; Aitken error %.2e, %.2f flow solves/step\n",
              ratio, expl.y_m.size(), err, strong.mean_iterations);
}

TEST(AitkenRelaxation, ExplicitCouplingErrsAtModerateAddedMassWhileAitkenMatchesMonolithic) {
  const double ratio = 0.6;  // m_a/m of the Chang 2010 cylinder in water (0.58)
  const std::vector<double> mono = run_monolithic(ratio);
  const AddedMassRun expl = run_partitioned(ratio, explicit_coupling());
  ASSERT_TRUE(expl.finite);
  const double err_explicit = relative_error(expl.y_m, mono);
  const AddedMassRun strong = run_partitioned(ratio, strong_coupling());
  EXPECT_EQ(strong.unconverged_steps, 0);
  const double err_aitken = relative_error(strong.y_m, mono);
  // Stable (|slope| ≈ 0.6 < 1) but wrong: the lagged added-mass force shifts the effective
  // mass, and the 1.1 Hz forcing sits near f_n = 1.127 Hz in water (measured 0.286).
  EXPECT_GT(err_explicit, 0.1);
  EXPECT_LT(err_aitken, 1e-9);
  std::printf("m_a/m = %.1f: explicit error %.3e, Aitken error %.2e, %.2f flow solves/step\n", ratio,
              err_explicit, err_aitken, strong.mean_iterations);
}

// Runs 1 s of the forced added-mass problem (m_a/m 0.6, the Chang cylinder in water) at step
// dt, with a scatter on the force, the sub-iterations under constant relaxation (ω 0.5: linear convergence, so each step
// stops just inside its tolerance, as the flow's sub-iterations do). Returns the largest
// acceleration error that a step's final residual r implies, 4 r / Δt², and the mean flow
// solves per step.
std::pair<double, double> implied_acceleration_error(double dt, CouplingConfig cc) {
  const SpringMassDamperConfig c = chang2010(dt);
  const double ma = 0.6 * c.mass_kg_per_m;
  SpringMassDamper s(c);
  cc.aitken = false;
  cc.initial_omega = 0.5;
  cc.max_iterations = 200;
  AitkenRelaxation relax(cc);
  double worst = 0;
  long solves = 0;
  const int steps = int(std::lround(1.0 / dt));
  for (int n = 0; n < steps; ++n) {
    const double t_next = s.time_s() + s.step_s();
    // plus a step-to-step scatter of ±1 N/m (as a turbulent flow's), which no predictor foresees
    const Eigen::Vector2d scatter(0.0, double((n * 7919) % 13 - 6) / 6);
    const FlowStep flow = [&](const Motions& m, int) {
      return SectionForces{-ma * m[0].acceleration_mps2 + external_force(t_next, false) + scatter};
    };
    const CouplingStepSummary r = coupled_step(s, flow, relax);
    EXPECT_TRUE(r.converged);
    solves += r.iterations;
    worst = std::max(worst, 4 * r.final_residual_m() / (dt * dt));
  }
  return {worst, double(solves) / steps};
}

// A fixed displacement tolerance admits an acceleration error (and an added-mass force error)
// that grows as 1/Δt²; coupling.acceleration_tolerance_mps2 holds it at any Δt.
TEST(AitkenRelaxation, AccelerationToleranceHoldsTheForceErrorAsDtShrinks) {
  CouplingConfig fixed;
  fixed.relative_tolerance = 0;
  fixed.tolerance_m = 0.01 * 0.002 * 0.002 / 4;  // 0.01 m/s² at Δt 0.002 s
  CouplingConfig accel = fixed;
  accel.tolerance_m = 0;
  accel.acceleration_tolerance_mps2 = 0.01;
  const auto [f_coarse, n_f_coarse] = implied_acceleration_error(0.002, fixed);
  const auto [f_fine, n_f_fine] = implied_acceleration_error(0.0005, fixed);
  const auto [a_coarse, n_a_coarse] = implied_acceleration_error(0.002, accel);
  const auto [a_fine, n_a_fine] = implied_acceleration_error(0.0005, accel);
  std::printf("largest 4r/Δt², m/s² (flow solves per step): tolerance_m %.2e (%.2f) at Δt 0.002 s, %.2e (%.2f) "
              "at 0.0005 s; acceleration tolerance %.2e (%.2f), %.2e (%.2f)\n",
              f_coarse, n_f_coarse, f_fine, n_f_fine, a_coarse, n_a_coarse, a_fine, n_a_fine);
  EXPECT_LE(a_coarse, 0.01 * (1 + 1e-12));
  EXPECT_LE(a_fine, 0.01 * (1 + 1e-12));
  EXPECT_GT(f_fine, 0.01);  // the fixed tolerance lets it past 0.01 m/s² at the finer step
  EXPECT_GT(n_a_fine, n_f_fine);
  Config bad = Config::from_string("[coupling]\nacceleration_tolerance_mps2 = -1\n");
  EXPECT_THROW(CouplingConfig::from_config(bad.root().section("coupling")), InputError);
}

TEST(AitkenRelaxation, PlainFixedPointStallsWhereAitkenConverges) {
  CouplingConfig plain = strong_coupling();
  plain.aitken = false;
  plain.initial_omega = 1.0;  // unrelaxed Gauss–Seidel sub-iterations
  const AddedMassRun p = run_partitioned(1.7, plain, false, 20);
  EXPECT_EQ(p.unconverged_steps, int(p.y_m.size()));
  CouplingConfig fixed = plain;
  fixed.initial_omega = 0.3;  // constant relaxation converges when ω < 2/(1 + 1.7), slowly
  const AddedMassRun f = run_partitioned(1.7, fixed, false, 100);
  const AddedMassRun a = run_partitioned(1.7, strong_coupling(), false, 100);
  EXPECT_GT(f.mean_iterations, 3 * a.mean_iterations);
  std::printf("m_a/m = 1.7: constant omega 0.3 %.1f flow solves/step, Aitken %.1f\n", f.mean_iterations,
              a.mean_iterations);
}

TEST(AitkenRelaxation, TwoDirectionsConvergeToMonolithic) {
  for (double ratio : {0.6, 1.7}) {
    const std::vector<double> mono = run_monolithic(ratio, true);
    const AddedMassRun strong = run_partitioned(ratio, strong_coupling(), true);
    EXPECT_EQ(strong.unconverged_steps, 0) << ratio;
    const double err = relative_error(strong.y_m, mono);
    // Two eigenvalues: Aitken is no longer exact in one update and stops at ‖r‖ ≤ 1e-13 m,
    // which leaves a force error m_a ‖r‖/(βΔt²) ≈ 1e-7 N/m per step (measured 5e-9 relative).
    EXPECT_LT(err, 1e-7) << ratio;
    std::printf("x-y, m_a/m = %.1f: Aitken error %.2e, %.2f flow solves/step\n", ratio, err,
                strong.mean_iterations);
  }
}

TEST(AitkenRelaxation, SummaryReportsResidualsPerSubIteration) {
  SpringMassDamper s(model_structure(false));
  AitkenRelaxation aitken(strong_coupling());
  const double ma = 1.7 * s.config().mass_kg_per_m;
  const FlowStep flow = [&](const Motions& m, int) {
    return SectionForces{-ma * m[0].acceleration_mps2 + external_force(s.time_s() + s.step_s(), false)};
  };
  const CouplingStepSummary r = coupled_step(s, flow, aitken);
  ASSERT_EQ(r.residual_m.size(), std::size_t(r.iterations));
  EXPECT_EQ(r.omega.size(), std::size_t(r.iterations - 1));
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.why, "tolerance");
  // The first ω is initial_omega; the secant then lands on 1/(1 + m_a/m_eff) ≈ 1/2.7.
  EXPECT_EQ(r.omega.front(), 0.5);
  EXPECT_NEAR(r.omega.back(), 1 / 2.7, 0.01);
  EXPECT_LT(r.residual_m.back(), 1e-13);
  EXPECT_GT(r.residual_m.front(), 1e6 * r.residual_m.back());
}

TEST(CouplingConfig, ReadsAndValidates) {
  Config cfg = Config::from_string("[coupling]\nmax_iterations = 8\ntolerance_m = 1e-7\nrelaxation = \"constant\"\n");
  const CouplingConfig c = CouplingConfig::from_config(cfg.root().section("coupling"));
  EXPECT_EQ(c.max_iterations, 8);
  EXPECT_EQ(c.tolerance_m, 1e-7);
  EXPECT_FALSE(c.aitken);
  CouplingConfig bad;
  bad.max_iterations = 0;
  EXPECT_THROW(AitkenRelaxation{bad}, InputError);
}

// A spring–mass–damper and its Aitken relaxation saved mid-run and loaded into fresh objects
// go on exactly as the originals (the checkpoint of a coupled run); a state of another model
// is refused.
TEST(SpringMassDamper, SavedStateContinuesBitIdentically) {
  SpringMassDamperConfig c = chang2010(0.01);
  c.initial_velocity_mps = {0, 0.3};
  CouplingConfig cc;
  cc.max_iterations = 8;
  // an added-mass load (0.8 of the structural mass) and a lift that follows the velocity
  const FlowStep flow = [&](const Motions& m, int) {
    return SectionForces{Eigen::Vector2d(0, -0.8 * c.mass_kg_per_m * m[0].acceleration_mps2.y() + 2.0 * m[0].velocity_mps.y())};
  };
  SpringMassDamper a(c);
  AitkenRelaxation ra(cc);
  for (int n = 0; n < 30; ++n) coupled_step(a, flow, ra);
  std::stringstream state;
  a.save(state);
  ra.save(state);
  SpringMassDamper b(c);
  AitkenRelaxation rb(cc);
  b.load(state);
  rb.load(state);
  for (int n = 0; n < 20; ++n) {
    const CouplingStepSummary sa = coupled_step(a, flow, ra), sb = coupled_step(b, flow, rb);
    ASSERT_EQ(sa.omega, sb.omega) << "step " << n;
  }
  EXPECT_EQ(a.time_s(), b.time_s());
  EXPECT_EQ(a.motion()[0].displacement_m, b.motion()[0].displacement_m);
  EXPECT_EQ(a.motion()[0].velocity_mps, b.motion()[0].velocity_mps);
  EXPECT_EQ(a.committed_forces_N_per_m()[0], b.committed_forces_N_per_m()[0]);
  std::stringstream spring;
  a.save(spring);
  HarmonicMotionConfig hc;
  hc.time_step_s = 0.01;
  HarmonicMotion h(hc);
  EXPECT_THROW(h.load(spring), std::runtime_error);
}

TEST(HarmonicMotion, PrescribedMotionConvergesInOnePassAndKeepsTheForces) {
  HarmonicMotionConfig c;
  c.amplitude_m = {0, 0.2 * 0.0889};  // A/D = 0.2
  c.frequency_Hz = 1.1;
  c.time_step_s = 0.01;
  HarmonicMotion s(c);
  AitkenRelaxation aitken;
  const FlowStep flow = [](const Motions& m, int) { return SectionForces{Eigen::Vector2d(1.0, m[0].velocity_mps.y())}; };
  for (int n = 0; n < 100; ++n) {
    const CouplingStepSummary r = coupled_step(s, flow, aitken);
    ASSERT_TRUE(r.converged);
    ASSERT_EQ(r.iterations, 1);
  }
  const double w = 2 * kPi * 1.1;
  EXPECT_NEAR(s.time_s(), 1.0, 1e-15);
  EXPECT_NEAR(s.motion()[0].displacement_m.y(), 0.01778 * std::sin(w), 1e-15);
  EXPECT_NEAR(s.motion()[0].velocity_mps.y(), 0.01778 * w * std::cos(w), 1e-14);
  EXPECT_EQ(s.committed_forces_N_per_m()[0].y(), s.motion()[0].velocity_mps.y());
}

TEST(ConstantVelocityMotion, MovesAtItsVelocityFromTheStart) {
  ConstantVelocityMotion s("body", Eigen::Vector2d(0.5, -0.25), 0.01);
  AitkenRelaxation aitken;
  const FlowStep flow = [](const Motions&, int) { return SectionForces{Eigen::Vector2d(1.0, 2.0)}; };
  for (int n = 0; n < 100; ++n) ASSERT_EQ(coupled_step(s, flow, aitken).iterations, 1);
  EXPECT_NEAR(s.motion()[0].displacement_m.x(), 0.5, 1e-14);
  EXPECT_NEAR(s.motion()[0].displacement_m.y(), -0.25, 1e-14);
  EXPECT_EQ(s.motion()[0].velocity_mps, Eigen::Vector2d(0.5, -0.25));
  EXPECT_THROW(ConstantVelocityMotion("body", Eigen::Vector2d(NAN, 0), 0.01), InputError);
}

TEST(TableMotion, InterpolatesTheSamplesAndStopsAtTheirEnd) {
  // y(t) = t² sampled at t = 0.1, 0.2, …, 1.0 with velocities 2t: between samples the motion is
  // linear in both; without velocity columns the velocity is the central difference.
  TableMotionConfig c;
  for (int i = 1; i <= 10; ++i) {
    const double t = 0.1 * i;
    c.time_s.push_back(t);
    c.displacement_m.emplace_back(0.5 * t, t * t);
    c.velocity_mps.emplace_back(0.5, 2 * t);
  }
  c.time_step_s = 0.05;
  TableMotion s(c);
  EXPECT_DOUBLE_EQ(s.motion()[0].displacement_m.y(), 0.01);  // before the first sample: the first row
  const ComponentMotion m = s.at(0.45);
  EXPECT_NEAR(m.displacement_m.y(), 0.5 * (0.16 + 0.25), 1e-15);
  EXPECT_NEAR(m.displacement_m.x(), 0.225, 1e-15);
  EXPECT_NEAR(m.velocity_mps.y(), 0.9, 1e-15);
  EXPECT_NEAR(m.acceleration_mps2.y(), 2.0, 1e-12);
  EXPECT_NEAR(s.at(1.0).displacement_m.y(), 1.0, 1e-15);
  AitkenRelaxation aitken;
  const FlowStep flow = [](const Motions&, int) { return SectionForces{Eigen::Vector2d(1.0, 2.0)}; };
  for (int n = 0; n < 19; ++n) ASSERT_EQ(coupled_step(s, flow, aitken).iterations, 1);
  EXPECT_NEAR(s.motion()[0].displacement_m.y(), 0.95 * 0.95 + 0.0025, 1e-12);  // linear between 0.9 and 1.0
  EXPECT_THROW(s.at(1.01), InputError);                                          // past the table

  TableMotionConfig d = c;
  d.velocity_mps.clear();
  EXPECT_NEAR(TableMotion(d).at(0.5).velocity_mps.y(), (0.36 - 0.16) / 0.2, 1e-12);
  d.time_s[4] = d.time_s[3];
  EXPECT_THROW(TableMotion{d}, InputError);  // times must increase
  d.time_s.resize(1);
  EXPECT_THROW(TableMotion{d}, InputError);  // a single sample is no motion
}

// ---------------------------------------------------------------------------------------------

pcs::PcsCase pcs_case(const std::string& extra = "") {
  Config c = Config::from_string(
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 300\nevaluation = 1\n" + extra,
      "case.toml");
  return pcs::PcsCase::from_config(c.root(), c);
}

// Drives the structure through coupled_step with a flow that returns fixed section forces, and
// compares the contact force of every step of the evaluation window with run_pcs.
void expect_matches_run_pcs(const pcs::PcsCase& pc, pcs::AeroLoad& aero, PantographStructureConfig cfg,
                            const SectionForces& f, double rel_tol) {
  const pcs::PcsResult ref = pcs::run_pcs(pc, aero);
  ASSERT_TRUE(ref.failure.empty()) << ref.failure;
  PantographStructure s(pc, cfg, f);
  EXPECT_NEAR(s.simulator().uplift_N(), ref.uplift_N, 1e-9 * std::abs(ref.uplift_N));
  const double dt = s.step_s();
  const long total = long(std::llround(pc.duration_s() / dt));
  const long run_in = long(std::llround(pc.run_in_m / pc.speed_mps() / dt));
  ASSERT_EQ(std::size_t(total - run_in), ref.contact_force_N.size());
  CouplingConfig cc;
  cc.max_iterations = 3;
  AitkenRelaxation aitken(cc);
  const FlowStep flow = [&](const Motions&, int) { return f; };
  double worst = 0, worst_angle_deg = 0;
  for (long step = 1; step <= total; ++step) {
    const CouplingStepSummary r = coupled_step(s, flow, aitken);
    ASSERT_TRUE(r.converged);  // the forces do not depend on the motion: one pass and a check
    if (step <= run_in) continue;
    const std::size_t k = std::size_t(step - run_in - 1);
    worst = std::max(worst, std::abs(s.simulator().contact_force_N() - ref.contact_force_N[k]));
    ASSERT_EQ(s.motion()[0].displacement_m.y(), s.simulator().q()(3));
    ASSERT_EQ(s.motion()[1].velocity_mps.y(), s.simulator().v()(2));
    if (k % std::size_t(ref.kinematics_stride) == 0)
      worst_angle_deg = std::max(
          worst_angle_deg, std::abs(s.frame_pose().lower_arm_angle_rad * 180 / kPi -
                                    ref.lower_arm_angle_deg[k / std::size_t(ref.kinematics_stride)]));
  }
  EXPECT_LE(worst, rel_tol * ref.raw.max_N) << "largest contact-force difference " << worst << " N";
  EXPECT_LT(worst_angle_deg, 1e-9);  // both Newton solves stop at |Φ| < 1e-13
  std::printf("pantograph vs run_pcs over %zu steps: max |ΔF_c| = %.3e N, max |Δδ| = %.3e deg\n",
              ref.contact_force_N.size(), worst, worst_angle_deg);
}

TEST(PantographStructure, ZeroAeroForcesReproduceRunPcs) {
  const pcs::PcsCase pc = pcs_case();
  pcs::NoAero none;
  // Same operations in the same order: bit-for-bit.
  expect_matches_run_pcs(pc, none, {}, SectionForces(2, Eigen::Vector2d::Zero()), 0.0);
}

TEST(PantographStructure, ConstantSectionForcesMatchConstantAero) {
  const pcs::PcsCase pc = pcs_case();
  pcs::ConstantAero constant((Eigen::VectorXd(4) << 5.0, 10.0, 20.0, -15.0).finished());
  PantographStructureConfig cfg;
  cfg.other_forces_N = {5.0, 10.0, 0.0, 0.0};
  // Lift per unit span such that span × lift gives 20 N on the pan head, −15 N on the strip;
  // the drag (x) is not applied.
  const SectionForces f{Eigen::Vector2d(40.0, -15.0 / cfg.contact_strip_span_m),
                        Eigen::Vector2d(12.0, 20.0 / cfg.pan_head_span_m)};
  // (20/1.94)·1.94 may differ from 20 in the last bit; nothing else differs.
  expect_matches_run_pcs(pc, constant, cfg, f, 1e-12);
}

TEST(PantographStructure, FrameRatesMatchFiniteDifferencesOfTheAngles) {
  PantographStructure s(pcs_case());
  const FlowStep flow = [](const Motions&, int) { return SectionForces(2, Eigen::Vector2d::Zero()); };
  CouplingConfig cc;
  cc.max_iterations = 1;
  AitkenRelaxation aitken(cc);
  std::vector<FramePose> poses;
  for (int n = 0; n < 3000; ++n) {
    coupled_step(s, flow, aitken);
    poses.push_back(s.frame_pose());
  }
  const double dt = s.step_s();
  double worst = 0, scale = 0;
  for (std::size_t n = 1; n + 1 < poses.size(); ++n) {
    const double fd = (poses[n + 1].upper_frame_angle_rad - poses[n - 1].upper_frame_angle_rad) / (2 * dt);
    worst = std::max(worst, std::abs(fd - poses[n].upper_frame_rate_radps));
    scale = std::max(scale, std::abs(poses[n].upper_frame_rate_radps));
    ASSERT_TRUE(poses[n].converged);
  }
  // The central difference is O(Δt²) accurate, and Newmark's velocity is the mean of the
  // displacement increments only to O(Δt²): 1 % of the largest rate bounds both.
  EXPECT_LT(worst, 1e-2 * scale) << worst << " of " << scale;
  EXPECT_GT(scale, 0.0);
}

// Added mass on both sections (0.3 and 0.5 kg/m, a quarter of the strip's and pan head's mass
// per span) and a lift that follows the strip's velocity: every step needs sub-iterations.
SectionForces section_forces(const Motions& m) {
  return {Eigen::Vector2d(0, -12.5 - 0.3 * m[0].acceleration_mps2.y() - 30 * m[0].velocity_mps.y()),
          Eigen::Vector2d(0, 10.0 - 0.5 * m[1].acceleration_mps2.y())};
}

constexpr int kPanHead = 2;  // li2025_table1: lower_arm, upper_frame, pan_head, contact_strip

// A tolerance near the round-off of mm motions: the first flow solve of a step never suffices.
CouplingConfig tight_coupling() {
  CouplingConfig cc;
  cc.max_iterations = 8;
  cc.tolerance_m = 1e-14;
  cc.relative_tolerance = 0;
  return cc;
}

// A load model with a history (a lift lagging F0 − c ẏ on the pan head) added to the section
// forces: however many sub-iterations solve a step, it is committed once, after the step, and
// no sub-iteration moves it; the structure equals a plain simulator stepped once per step
// with each step's converged forces, bit for bit.
TEST(PantographStructure, AddedLoadModelCommitsOncePerStepWhateverTheSubIterations) {
  const pcs::PcsCase pc = pcs_case();
  pcs::test_loads::LaggedLift lift(kPanHead, 10.0, 20.0, 5e-3), lift_ref(kPanHead, 10.0, 20.0, 5e-3);
  PantographStructure s(pc, {}, {}, &lift);
  pcs::SettableAero section_ref(pc.pantograph.dof());
  pcs::SumAero load_ref(section_ref, lift_ref);
  pcs::PcsSimulator ref(pc, load_ref);
  ref.initialise();
  EXPECT_EQ(s.simulator().uplift_N(), ref.uplift_N());

  AitkenRelaxation aitken(tight_coupling());
  double lift_at_step_start = 0;
  const FlowStep flow = [&](const Motions& m, int) {
    EXPECT_EQ(lift.lift_N(), lift_at_step_start) << "a sub-iteration moved the load's state";
    return section_forces(m);
  };
  long flow_solves = 0;
  const int steps = 400;
  for (int n = 0; n < steps; ++n) {
    lift_at_step_start = lift.lift_N();
    const CouplingStepSummary r = coupled_step(s, flow, aitken);
    ASSERT_GE(r.iterations, 2) << "step " << n;
    flow_solves += r.iterations;
    ASSERT_EQ(lift.commits(), n + 1);
    section_ref.set(s.lumped_forces_N(s.committed_forces_N_per_m()));
    ref.advance();
    ASSERT_EQ(lift.lift_N(), lift_ref.lift_N()) << "step " << n;
    ASSERT_EQ(s.simulator().contact_force_N(), ref.contact_force_N()) << "step " << n;
    ASSERT_TRUE(s.simulator().q() == ref.q()) << "step " << n;
    ASSERT_TRUE(s.simulator().v() == ref.v()) << "step " << n;
  }
  // one evaluation at initialisation, then one per trial: the prediction and each flow solve
  EXPECT_EQ(lift.evaluations(), 1 + steps + flow_solves);
  EXPECT_NE(lift.lift_N(), 0.0);
}

// A pantograph structure (with the frame lift and an added load model with a history) and its
// Aitken relaxation saved mid-run and loaded into fresh objects go on exactly as the originals;
// a record of another model or cut short is refused.
TEST(PantographStructure, SavedStateContinuesBitIdentically) {
  const pcs::PcsCase pc = pcs_case("[frame_aero]\nmodel = \"quasi_steady\"\n");
  const SectionForces f0{Eigen::Vector2d(0, -12.5), Eigen::Vector2d(0, 10.0)};
  pcs::test_loads::LaggedLift lift_a(kPanHead, 10.0, 20.0, 5e-3), lift_b(kPanHead, 10.0, 20.0, 5e-3);
  const CouplingConfig cc = tight_coupling();
  const FlowStep flow = [](const Motions& m, int) { return section_forces(m); };
  PantographStructure a(pc, {}, f0, &lift_a);
  AitkenRelaxation ra(cc);
  for (int n = 0; n < 300; ++n) coupled_step(a, flow, ra);
  std::stringstream state;
  a.save(state);
  const std::string record = state.str();  // the structure's part alone
  ra.save(state);
  PantographStructure b(pc, {}, f0, &lift_b);
  AitkenRelaxation rb(cc);
  b.load(state);
  rb.load(state);
  EXPECT_EQ(b.time_s(), a.time_s());
  EXPECT_EQ(b.simulator().uplift_N(), a.simulator().uplift_N());
  long relaxed_steps = 0;
  for (int n = 0; n < 300; ++n) {
    const CouplingStepSummary sa = coupled_step(a, flow, ra), sb = coupled_step(b, flow, rb);
    relaxed_steps += sa.omega.empty() ? 0 : 1;
    ASSERT_EQ(sa.omega, sb.omega) << "step " << n;
    ASSERT_EQ(sa.residual_m, sb.residual_m) << "step " << n;
    ASSERT_EQ(a.simulator().contact_force_N(), b.simulator().contact_force_N()) << "step " << n;
    for (std::size_t c = 0; c < 2; ++c) {
      ASSERT_EQ(a.motion()[c].displacement_m, b.motion()[c].displacement_m) << "step " << n;
      ASSERT_EQ(a.motion()[c].velocity_mps, b.motion()[c].velocity_mps) << "step " << n;
      ASSERT_EQ(a.motion()[c].acceleration_mps2, b.motion()[c].acceleration_mps2) << "step " << n;
      ASSERT_EQ(a.committed_forces_N_per_m()[c], b.committed_forces_N_per_m()[c]) << "step " << n;
    }
    ASSERT_EQ(a.frame_pose().lower_arm_angle_rad, b.frame_pose().lower_arm_angle_rad) << "step " << n;
    ASSERT_EQ(a.frame_pose().upper_frame_rate_radps, b.frame_pose().upper_frame_rate_radps) << "step " << n;
    ASSERT_EQ(lift_a.lift_N(), lift_b.lift_N()) << "step " << n;
  }
  EXPECT_EQ(a.time_s(), b.time_s());
  EXPECT_TRUE(a.simulator().a() == b.simulator().a());
  EXPECT_EQ(relaxed_steps, 300) << "steps without a relaxed sub-iteration use no Aitken state";

  // A spring–mass–damper's record, and the pantograph's cut anywhere, are refused.
  SpringMassDamper spring(chang2010(0.01));
  std::stringstream spring_record;
  spring.save(spring_record);
  pcs::test_loads::LaggedLift lift_c(kPanHead, 10.0, 20.0, 5e-3);
  PantographStructure c(pc, {}, f0, &lift_c);
  EXPECT_THROW(c.load(spring_record), std::runtime_error);
  std::stringstream pantograph_record(record);
  EXPECT_THROW(spring.load(pantograph_record), std::runtime_error);
  for (std::size_t len = 0; len < record.size(); ++len) {
    std::stringstream cut(record.substr(0, len));
    EXPECT_THROW(c.load(cut), std::runtime_error) << "cut at " << len << " of " << record.size();
  }
}

TEST(PantographStructure, RejectsUnknownMassAndBadSpan) {
  PantographStructureConfig cfg;
  cfg.pan_head_mass = "bow";
  EXPECT_THROW((PantographStructure{pcs_case(), cfg}), InputError);
  cfg = {};
  cfg.contact_strip_span_m = 0;
  EXPECT_THROW((PantographStructure{pcs_case(), cfg}), InputError);
  cfg = {};
  cfg.other_forces_N = {1.0};
  EXPECT_THROW((PantographStructure{pcs_case(), cfg}), InputError);
}

}  // namespace
}  // namespace panto::hifi
