// Boundary conditions in a channel: velocity inlet, pressure outlet, no-slip and slip walls.
#include <gtest/gtest.h>

#include <cmath>

#include "hifi/flow/flow_solver.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

// Plane Poiseuille flow: a uniform inflow U develops between no-slip walls into
// u(y) = 6 U y (H − y)/H², centre-line 1.5 U, with dp/dx = −12 ν U / H² (kinematic).
TEST(Channel, PoiseuilleProfileAndPressureGradient) {
  const double L = 4, H = 1, U = 1, nu = 0.1;  // Re_H = 10: developed after ≈ 0.5 H
  const int ni = 80, nj = 20;
  const Mesh m = assemble_mesh({testing::uniform_block(0, L, 0, H, ni, nj, {"inlet", "outlet", "wall", "wall"})});
  FlowSettings s;
  s.nu_m2ps = nu;
  s.dt_s = 0.05;
  s.convection = ConvectionScheme::kLinearUpwind;
  FlowBoundary inlet, outlet, wall;
  inlet.kind = FlowBoundary::Kind::kVelocityInlet;
  inlet.U_mps = Vec(U, 0);
  outlet.kind = FlowBoundary::Kind::kPressureOutlet;
  FlowSolver f(m, s, {{"inlet", inlet}, {"outlet", outlet}, {"wall", wall}});
  f.initialise([&](const Vec&) { return Vec(U, 0); }, [](const Vec&) { return 0.0; });
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(f.step().finite);
  // profile at x ≈ 3 H (column i = 60): second-order FV on 20 cells across, 1 %
  double max_err = 0;
  for (int j = 0; j < nj; ++j) {
    const int c = m.cell_index(0, 60, j);
    const double y = m.C[std::size_t(c)].y();
    max_err = std::max(max_err, std::abs(f.u()[std::size_t(c)] - 6 * U * y * (H - y) / (H * H)));
  }
  EXPECT_LT(max_err, 0.015 * 1.5 * U);
  // pressure gradient between x ≈ 2 and 3.5 along the centre
  const int jc = nj / 2;
  const int c1 = m.cell_index(0, 40, jc), c2 = m.cell_index(0, 70, jc);
  const double dpdx = (f.p()[std::size_t(c2)] - f.p()[std::size_t(c1)]) / (m.C[std::size_t(c2)].x() - m.C[std::size_t(c1)].x());
  EXPECT_NEAR(dpdx / (-12 * nu * U / (H * H)), 1.0, 0.02);
}

// Between slip walls a uniform stream stays uniform and the pressure flat (to the solver
// tolerance): no wall shear, no blockage.
TEST(Channel, SlipWallsKeepAUniformStream) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 4, 0, 1, 40, 10, {"inlet", "outlet", "slip", "slip"})});
  FlowSettings s;
  s.nu_m2ps = 0.01;
  s.dt_s = 0.05;
  FlowBoundary inlet, outlet, slip;
  inlet.kind = FlowBoundary::Kind::kVelocityInlet;
  inlet.U_mps = Vec(2.0, 0);
  outlet.kind = FlowBoundary::Kind::kPressureOutlet;
  slip.kind = FlowBoundary::Kind::kSlipWall;
  FlowSolver f(m, s, {{"inlet", inlet}, {"outlet", outlet}, {"slip", slip}});
  f.initialise([](const Vec&) { return Vec(2.0, 0); }, [](const Vec&) { return 0.0; });
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(f.step().finite);
  for (int c = 0; c < m.n_cells; ++c) {
    EXPECT_NEAR(f.u()[std::size_t(c)], 2.0, 1e-6);
    EXPECT_NEAR(f.v()[std::size_t(c)], 0.0, 1e-6);
    EXPECT_NEAR(f.p()[std::size_t(c)], 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace panto::hifi
