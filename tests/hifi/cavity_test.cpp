// Lid-driven cavity against Ghia, Ghia & Shin (1982), centre-line velocity profiles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/csv.h"
#include "hifi/flow/flow_solver.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

struct CavityResult {
  double max_u_error = 0, max_v_error = 0;
  int steps = 0;
};

// Unit cavity, lid at y = 1 moving at 1 m/s, ν = 1/Re; marched to a steady state.
CavityResult run_cavity(int n, double Re, int max_steps, double dt, ConvectionScheme scheme) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, n, n, {"wall", "wall", "wall", "lid"})});
  FlowSettings s;
  s.nu_m2ps = 1.0 / Re;
  s.dt_s = dt;
  s.correctors = 2;
  s.convection = scheme;
  FlowBoundary wall, lid;
  lid.U_mps = Vec(1.0, 0.0);
  FlowSolver solver(m, s, {{"wall", wall}, {"lid", lid}});
  solver.initialise([](const Vec&) { return Vec::Zero(); }, [](const Vec&) { return 0.0; });
  CavityResult res;
  std::vector<double> last = solver.u();
  for (int i = 0; i < max_steps; ++i) {
    const StepReport r = solver.step();
    EXPECT_TRUE(r.finite);
    ++res.steps;
    double change = 0;
    for (std::size_t c = 0; c < last.size(); ++c) change = std::max(change, std::abs(solver.u()[c] - last[c]));
    last = solver.u();
    if (change < 1e-7 * dt / 0.01) break;
  }
  // Centre lines fall on faces (n even): average the two neighbouring cells.
  auto u_at = [&](double y) {
    const double jf = y * n - 0.5;
    const int j0 = std::clamp(int(std::floor(jf)), 0, n - 2);
    const double t = std::clamp(jf - j0, 0.0, 1.0);
    auto u_col = [&](int j) {
      return 0.5 * (solver.u()[std::size_t(m.cell_index(0, n / 2 - 1, j))] + solver.u()[std::size_t(m.cell_index(0, n / 2, j))]);
    };
    return (1 - t) * u_col(j0) + t * u_col(j0 + 1);
  };
  auto v_at = [&](double x) {
    const double iff = x * n - 0.5;
    const int i0 = std::clamp(int(std::floor(iff)), 0, n - 2);
    const double t = std::clamp(iff - i0, 0.0, 1.0);
    auto v_row = [&](int i) {
      return 0.5 * (solver.v()[std::size_t(m.cell_index(0, i, n / 2 - 1))] + solver.v()[std::size_t(m.cell_index(0, i, n / 2))]);
    };
    return (1 - t) * v_row(i0) + t * v_row(i0 + 1);
  };
  const std::string dir = std::string(PANTO_SOURCE_DIR) + "/studies/lid_driven_cavity/";
  const std::string col = Re < 500 ? "re100" : "re1000";
  const CsvTable gu = read_csv(dir + "ghia1982_u.csv"), gv = read_csv(dir + "ghia1982_v.csv");
  for (std::size_t k = 0; k < gu.rows(); ++k) {
    const double y = gu.column("y_m")[k];
    if (y <= 0 || y >= 1) continue;  // the walls themselves
    res.max_u_error = std::max(res.max_u_error, std::abs(u_at(y) - gu.column("u_" + col + "_mps")[k]));
  }
  for (std::size_t k = 0; k < gv.rows(); ++k) {
    const double x = gv.column("x_m")[k];
    if (x <= 0 || x >= 1) continue;
    res.max_v_error = std::max(res.max_v_error, std::abs(v_at(x) - gv.column("v_" + col + "_mps")[k]));
  }
  std::printf("cavity Re %.0f, %d x %d: %d steps, max |u - Ghia| %.4f, max |v - Ghia| %.4f (lid speed 1)\n", Re, n, n,
              res.steps, res.max_u_error, res.max_v_error);
  return res;
}

// 64² central differences: the centre-line profiles within 2 % of the lid speed of Ghia's
// 129² multigrid solution at every tabulated point (discretisation error of the coarser grid).
TEST(Cavity, Re100MatchesGhia) {
  const CavityResult r = run_cavity(64, 100, 3000, 0.05, ConvectionScheme::kCentral);
  EXPECT_LT(r.max_u_error, 0.02);
  EXPECT_LT(r.max_v_error, 0.02);
}

// Re 1000 has thin wall layers; linear-upwind convection (central is unbounded at a cell
// Reynolds number of 16): on 64² the profiles are within 5 % of the lid speed.
TEST(Cavity, Re1000MatchesGhia) {
  const CavityResult r = run_cavity(64, 1000, 4000, 0.05, ConvectionScheme::kLinearUpwind);
  EXPECT_LT(r.max_u_error, 0.05);
  EXPECT_LT(r.max_v_error, 0.05);
}

}  // namespace
}  // namespace panto::hifi
