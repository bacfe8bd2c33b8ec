// Verification of the incompressible solver: Taylor–Green vortex (analytic decay) for the
// observed order in space and time; lid-driven cavity against Ghia, Ghia & Shin (1982).
#include "hifi/flow/flow_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

// 2D Taylor–Green vortex on [0, 2π]², periodic: u = −cos x sin y F, v = sin x cos y F,
// p = −¼(cos 2x + cos 2y) F², F = exp(−2νt). An exact solution of the Navier–Stokes equations.
struct TaylorGreen {
  double nu;
  Vec U(const Vec& x, double t) const {
    const double F = std::exp(-2 * nu * t);
    return {-std::cos(x.x()) * std::sin(x.y()) * F, std::sin(x.x()) * std::cos(x.y()) * F};
  }
  double p(const Vec& x, double t) const {
    const double F = std::exp(-2 * nu * t);
    return -0.25 * (std::cos(2 * x.x()) + std::cos(2 * x.y())) * F * F;
  }
};

// RMS over cells of x − ref: the time error of a run against a Δt/16 run on the same grid.
double rms_distance(const std::vector<double>& x, const std::vector<double>& ref) {
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - ref[i]) * (x[i] - ref[i]);
  return std::sqrt(s / double(x.size()));
}

// L2 velocity error at t_end, relative to the analytic field.
double tgv_error(int n, double dt, double t_end, ConvectionScheme scheme, std::vector<double>* u_out = nullptr,
                 bool extrapolate = true, int outer_correctors = 1) {
  const double L = 2 * kPi;
  const Mesh m = assemble_mesh({testing::uniform_block(0, L, 0, L, n, n,
                                                       {"periodic", "periodic", "periodic", "periodic"})});
  const TaylorGreen tg{0.05};
  FlowSettings s;
  s.nu_m2ps = tg.nu;
  s.dt_s = dt;
  s.correctors = 3;
  s.convection = scheme;
  s.extrapolate_explicit = extrapolate;
  s.outer_correctors = outer_correctors;
  s.pressure.tolerance = 1e-10;
  s.pressure_tolerance_nonfinal = 1e-10;
  s.momentum_tolerance = 1e-12;
  s.momentum_sweeps = 200;
  FlowSolver solver(m, s, {});
  solver.initialise([&](const Vec& x) { return tg.U(x, 0); }, [&](const Vec& x) { return tg.p(x, 0); });
  const int steps = int(std::lround(t_end / dt));
  for (int i = 0; i < steps; ++i) {
    const StepReport r = solver.step();
    EXPECT_TRUE(r.finite);
  }
  if (u_out) *u_out = solver.u();
  double e = 0, ref = 0;
  for (int c = 0; c < m.n_cells; ++c) {
    const Vec ua = tg.U(m.C[std::size_t(c)], solver.time_s());
    e += (std::pow(solver.u()[std::size_t(c)] - ua.x(), 2) + std::pow(solver.v()[std::size_t(c)] - ua.y(), 2)) *
         m.V[std::size_t(c)];
    ref += ua.squaredNorm() * m.V[std::size_t(c)];
  }
  return std::sqrt(e / ref);
}

TEST(FlowSolver, TaylorGreenSecondOrderInSpace) {
  // Δt small enough that the time error is far below the space error on these grids.
  const double e1 = tgv_error(16, 0.01, 0.5, ConvectionScheme::kCentral);
  const double e2 = tgv_error(32, 0.01, 0.5, ConvectionScheme::kCentral);
  const double e3 = tgv_error(64, 0.01, 0.5, ConvectionScheme::kCentral);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  std::printf("TGV space: L2 errors %.3e %.3e %.3e, observed orders %.3f %.3f\n", e1, e2, e3, p1, p2);
  EXPECT_GT(p1, 1.8) << e1 << " " << e2;
  EXPECT_GT(p2, 1.8) << e2 << " " << e3;
}

TEST(FlowSolver, TaylorGreenSecondOrderInTime) {
  // Same grid for all Δt; the error is measured against a Δt/16 run on that grid, which
  // removes the spatial error (the same in every run). The Rhie–Chow term of the face flux
  // carries an O(h² Δt) coupling error (rAU/Δt depends on Δt), first order in Δt on a fixed
  // grid: the grid is fine enough (64²) that the O(Δt²) error dominates over this Δt range.
  const int n = 64;
  const double T = 1.0;
  std::vector<double> ref, a, b, c;
  tgv_error(n, 0.2 / 16, T, ConvectionScheme::kCentral, &ref);
  tgv_error(n, 0.2, T, ConvectionScheme::kCentral, &a);
  tgv_error(n, 0.1, T, ConvectionScheme::kCentral, &b);
  tgv_error(n, 0.05, T, ConvectionScheme::kCentral, &c);
  auto dist = [&](const std::vector<double>& x) { return rms_distance(x, ref); };
  const double ea = dist(a), eb = dist(b), ec = dist(c);
  std::printf("TGV time: errors %.3e %.3e %.3e, observed orders %.3f %.3f\n", ea, eb, ec,
              std::log2(ea / eb), std::log2(eb / ec));
  EXPECT_GT(std::log2(ea / eb), 1.8) << ea << " " << eb;
  EXPECT_GT(std::log2(eb / ec), 1.8) << eb << " " << ec;
}

// FlowSettings::extrapolate_explicit = false lags the convecting flux and the explicit terms
// at tⁿ, as OpenFOAM's PISO: the convective linearisation is then first order in time
// (observed 1.27 from Δt 0.05 to 0.025, tending to 1; extrapolated: 2.57).
TEST(FlowSolver, LaggedExplicitTermsAreFirstOrderInTime) {
  const int n = 64;
  const double T = 1.0;
  std::vector<double> ref, a, b;
  tgv_error(n, 0.2 / 16, T, ConvectionScheme::kCentral, &ref);
  tgv_error(n, 0.05, T, ConvectionScheme::kCentral, &a, false);
  tgv_error(n, 0.025, T, ConvectionScheme::kCentral, &b, false);
  auto dist = [&](const std::vector<double>& x) { return rms_distance(x, ref); };
  const double order = std::log2(dist(a) / dist(b));
  std::printf("TGV time, lagged explicit terms: errors %.3e %.3e, observed order %.3f\n", dist(a), dist(b), order);
  EXPECT_GT(order, 0.7);
  EXPECT_LT(order, 1.5);
}

// PIMPLE outer iterations take the convecting flux and the explicit terms from the latest
// iterate: from the same lagged first guess the step converges towards the fully implicit
// BDF2 step, and second order in time comes back.
TEST(FlowSolver, OuterCorrectorsRestoreSecondOrderInTime) {
  const int n = 64;
  const double T = 1.0;
  std::vector<double> ref, a, b;
  tgv_error(n, 0.2 / 16, T, ConvectionScheme::kCentral, &ref);
  tgv_error(n, 0.05, T, ConvectionScheme::kCentral, &a, false, 3);
  tgv_error(n, 0.025, T, ConvectionScheme::kCentral, &b, false, 3);
  auto dist = [&](const std::vector<double>& x) { return rms_distance(x, ref); };
  const double order = std::log2(dist(a) / dist(b));
  std::printf("TGV time, lagged first guess, 3 outer iterations: errors %.3e %.3e, observed order %.3f\n", dist(a),
              dist(b), order);
  EXPECT_GT(order, 1.8);
}

}  // namespace
}  // namespace panto::hifi

namespace panto::hifi {
namespace {

TEST(FlowSolver, ResultsDoNotDependOnTheThreadCount) {
  // 64² cells span four row chunks, so the chunked sweeps and gathers are exercised.
  std::vector<double> u1, u3;
  set_solver_threads(1);
  tgv_error(64, 0.05, 0.5, ConvectionScheme::kLinearUpwind, &u1);
  set_solver_threads(3);
  tgv_error(64, 0.05, 0.5, ConvectionScheme::kLinearUpwind, &u3);
  set_solver_threads(1);
  EXPECT_EQ(u1, u3);  // bit for bit
}

}  // namespace
}  // namespace panto::hifi

namespace panto::hifi {
namespace {

// The viscous term is the divergence of the full stress ν_eff (∇u + ∇uᵀ). A shear u = sin ky
// under an eddy viscosity that varies across it, ν = ν0 + c (1 + ε sin kx): the full stress
// gives the force (−ν k² sin ky, ν' k cos ky), whose divergence-free part is −(ν0 + c) k² sin ky
// along x. So one small step decays the shear evenly in x and leaves v = 0. The Laplacian
// ∇·(ν ∇u) alone would decay it as (1 + ½ε sin kx) and turn it, v = −Δt (c ε k²/2) cos kx cos ky.
TEST(FlowSolver, ViscousTermIsTheDivergenceOfTheFullStress) {
  const double k = 2 * kPi, c = 0.01, eps = 0.5, dt = 1e-4;
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, 32, 32, {"periodic", "periodic", "periodic", "periodic"})});
  FlowSettings s;
  s.nu_m2ps = 1e-6;
  s.dt_s = dt;
  s.correctors = 3;
  s.pressure.tolerance = 1e-12;
  s.pressure_tolerance_nonfinal = 1e-12;
  s.momentum_tolerance = 1e-14;
  s.momentum_sweeps = 200;
  FlowSolver solver(m, s, {});
  solver.initialise([&](const Vec& x) { return Vec(std::sin(k * x.y()), 0); }, [](const Vec&) { return 0.0; });
  std::vector<double> nu_t(std::size_t(m.n_cells));
  for (int i = 0; i < m.n_cells; ++i) nu_t[std::size_t(i)] = c * (1 + eps * std::sin(k * m.C[std::size_t(i)].x()));
  solver.set_eddy_viscosity(nu_t);
  solver.step();
  const double v_laplacian = dt * c * eps * k * k / 2;  // the amplitude of v without ∇uᵀ
  double v_max = 0, e = 0, ref = 0;
  for (int i = 0; i < m.n_cells; ++i) {
    const Vec& x = m.C[std::size_t(i)];
    v_max = std::max(v_max, std::abs(solver.v()[std::size_t(i)]));
    const double du = solver.u()[std::size_t(i)] - std::sin(k * x.y());
    const double du_exact = -dt * (s.nu_m2ps + c) * k * k * std::sin(k * x.y());
    e += (du - du_exact) * (du - du_exact);
    ref += du_exact * du_exact;
  }
  std::printf("full stress: max |v| %.3g of the Laplacian form's %.3g; decay of u off by %.3g (L2)\n", v_max,
              v_laplacian, std::sqrt(e / ref));
  EXPECT_LT(v_max, 0.02 * v_laplacian);
  EXPECT_LT(std::sqrt(e / ref), 0.03);
}

}  // namespace
}  // namespace panto::hifi
