// body_force on fields set directly (FlowSolver::initialise), where the integrals are known
// by hand: no time stepping, so the only errors are the scheme's own (stated per test).
#include "hifi/flow/forces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hifi/grid/grid_gen.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

constexpr double kRho_kg_per_m3 = 1.2;
constexpr double kEps = std::numeric_limits<double>::epsilon();

FlowBoundary boundary(FlowBoundary::Kind kind, const Vec& U_mps = Vec::Zero()) {
  FlowBoundary b;
  b.kind = kind;
  b.U_mps = U_mps;
  return b;
}

// A closed wall in uniform pressure: ∮ p n dS = p ∮ n dS = 0. The face vectors of the
// O-grid's wall ring close exactly, so the force is zero to rounding. The body is a square
// turned by 0.37 rad off the origin, so no symmetry of the grid cancels the terms.
TEST(Forces, UniformPressureOnAClosedBodyGivesNoForce) {
  const Polygon body = Polygon::square(1.0, Vec(0.3, -0.2), 0.37);
  const Mesh m = assemble_mesh({o_grid(body, 64, 16, 0.01, 3.0).block});
  FlowSettings s;
  s.nu_m2ps = 0.01;
  const double p0_m2ps2 = 40;
  FlowSolver f(m, s,
               {{"wall", boundary(FlowBoundary::Kind::kWall)},
                {"farfield", [&] {
                   FlowBoundary b = boundary(FlowBoundary::Kind::kPressureOutlet);
                   b.p_m2ps2 = p0_m2ps2;
                   return b;
                 }()}});
  f.initialise([](const Vec&) { return Vec(0, 0); }, [&](const Vec&) { return p0_m2ps2; });
  const BodyForce F = body_force(f, "wall", kRho_kg_per_m3, s.nu_m2ps);
  const double scale_N_per_m = kRho_kg_per_m3 * p0_m2ps2 * 4.0;  // ρ p × perimeter
  EXPECT_LT(F.pressure_N_per_m.norm(), 100 * kEps * scale_N_per_m);
  EXPECT_EQ(F.viscous_N_per_m.norm(), 0.0);
}

// A straight wall at y = 0 under p = p0 − G x: the fluid pushes the wall out of the fluid
// (−y) with ∫ p dx = p0 L − G L²/2. The wall faces' centres lie straight below their cells'
// centres, so the extrapolation adds nothing and the midpoint rule is exact for the linear p.
TEST(Forces, PressureOnAWallPushesItOutOfTheFluid) {
  const double L = 2, h = 0.5, p0 = 3, G = 0.7;
  const Mesh m = assemble_mesh({testing::uniform_block(0, L, 0, h, 20, 5, {"in", "out", "bottom", "top"})});
  FlowSettings s;
  FlowSolver f(m, s,
               {{"in", boundary(FlowBoundary::Kind::kWall)},
                {"out", boundary(FlowBoundary::Kind::kWall)},
                {"bottom", boundary(FlowBoundary::Kind::kWall)},
                {"top", boundary(FlowBoundary::Kind::kWall)}});
  f.initialise([](const Vec&) { return Vec(0, 0); }, [&](const Vec& x) { return p0 - G * x.x(); });
  const BodyForce F = body_force(f, "bottom", kRho_kg_per_m3, s.nu_m2ps);
  const double expected = -kRho_kg_per_m3 * (p0 * L - G * L * L / 2);
  EXPECT_NEAR(F.pressure_N_per_m.y(), expected, 100 * kEps * std::abs(expected));
  EXPECT_NEAR(F.pressure_N_per_m.x(), 0.0, 100 * kEps * std::abs(expected));
}

// Plane Couette flow between a wall at rest (y' = 0) and a lid at y' = h moving at U:
// u = U y'/h, wall shear τ = μ U/h, so the fluid drags the lower wall along the flow with
// μ U L/h per unit span. The one-sided difference u_P/d is exact for the linear profile.
// The channel is turned by 0.6 rad (the force lies along the wall, not along x) and the fluid
// has a uniform wall-normal velocity W besides (suction), which carries no shear.
TEST(Forces, CouetteWallShearGivesItsDrag) {
  const double L = 2, h = 0.5, U = 3, W = 0.4, nu = 0.01, angle = 0.6;
  StructuredBlock b = testing::uniform_block(0, L, 0, h, 16, 8, {"in", "out", "bottom", "top"});
  const Eigen::Isometry2d X = testing::pose(0.5, -1.0, angle);
  for (auto& node : b.nodes) node = X * node;
  const Mesh m = assemble_mesh({b});
  const Vec t = X.linear() * Vec(1, 0), n = X.linear() * Vec(0, 1);  // along the wall, into the fluid
  FlowSettings s;
  s.nu_m2ps = nu;
  FlowSolver f(m, s,
               {{"in", boundary(FlowBoundary::Kind::kVelocityInlet)},
                {"out", boundary(FlowBoundary::Kind::kPressureOutlet)},
                {"bottom", boundary(FlowBoundary::Kind::kWall)},
                {"top", boundary(FlowBoundary::Kind::kWall, U * t)}});
  f.initialise(
      [&](const Vec& x) {
        const double y = (x - X.translation()).dot(n);
        return Vec(U * y / h * t + W * n);
      },
      [](const Vec&) { return 0.0; });
  const BodyForce F = body_force(f, "bottom", kRho_kg_per_m3, nu);
  const Vec expected = kRho_kg_per_m3 * nu * U / h * L * t;
  EXPECT_NEAR((F.viscous_N_per_m - expected).norm(), 0.0, 1e3 * kEps * expected.norm());
  EXPECT_EQ(F.pressure_N_per_m.norm(), 0.0);
  // ν_t adds to ν: twice the viscosity, twice the drag
  const std::vector<double> nu_t(std::size_t(m.n_cells), nu);
  const BodyForce F2 = body_force(f, "bottom", kRho_kg_per_m3, nu, nu_t);
  EXPECT_NEAR((F2.viscous_N_per_m - 2 * expected).norm(), 0.0, 2e3 * kEps * expected.norm());
  // the lid, moving at its prescribed U_mps: the fluid below is slower and holds it back
  const BodyForce lid = body_force(f, "top", kRho_kg_per_m3, nu);
  EXPECT_NEAR((lid.viscous_N_per_m + expected).norm(), 0.0, 1e3 * kEps * expected.norm());
}

// A wall moving with its grid feels the shear of the velocity relative to it: the same
// Couette profile, the grid (and with it the lid) moving at U. Relative to the lid the fluid
// is u − U = U (y'/h − 1), slower below, so the lid is held back with −μ U L/h.
TEST(Forces, AWallMovingWithItsGridFeelsTheRelativeShear) {
  const double L = 2, h = 0.5, U = 3, nu = 0.01;
  const Mesh m = assemble_mesh({testing::uniform_block(0, L, 0, h, 16, 8, {"in", "out", "bottom", "top"})});
  FlowSettings s;
  s.nu_m2ps = nu;
  FlowSolver f(m, s,
               {{"in", boundary(FlowBoundary::Kind::kVelocityInlet)},
                {"out", boundary(FlowBoundary::Kind::kPressureOutlet)},
                {"bottom", boundary(FlowBoundary::Kind::kWall)},
                {"top", boundary(FlowBoundary::Kind::kWall)}});
  f.initialise([&](const Vec& x) { return Vec(U * x.y() / h, 0); }, [](const Vec&) { return 0.0; });
  f.set_grid_velocity(std::vector<Vec>(std::size_t(m.n_cells), Vec(U, 0)));
  const BodyForce F = body_force(f, "top", kRho_kg_per_m3, nu);
  const double expected = -kRho_kg_per_m3 * nu * U / h * L;
  EXPECT_NEAR(F.viscous_N_per_m.x(), expected, 1e3 * kEps * std::abs(expected));
  EXPECT_NEAR(F.viscous_N_per_m.y(), 0.0, 1e3 * kEps * std::abs(expected));
}

// Plane Poiseuille flow u = 4 U y (h − y)/h²: the exact wall shear is 4 μ U/h; the one-sided
// difference u_P/d at the first centre d = h/(2 n) gives 4 μ U (h − d)/h², low by d/h. The
// drag therefore is 4 μ U L/h (1 − 1/(2n)) on every grid: first order, as forces.h states
// (valid for y⁺ ≲ 1, where the profile is linear over the first cell).
TEST(Forces, PoiseuilleWallShearIsFirstOrderInTheFirstCell) {
  const double L = 1, h = 1, U = 2, nu = 0.05;
  for (int n : {4, 8, 16}) {
    const Mesh m = assemble_mesh({testing::uniform_block(0, L, 0, h, 4, n, {"in", "out", "bottom", "top"})});
    FlowSettings s;
    s.nu_m2ps = nu;
    FlowSolver f(m, s,
                 {{"in", boundary(FlowBoundary::Kind::kVelocityInlet)},
                  {"out", boundary(FlowBoundary::Kind::kPressureOutlet)},
                  {"bottom", boundary(FlowBoundary::Kind::kWall)},
                  {"top", boundary(FlowBoundary::Kind::kWall)}});
    f.initialise([&](const Vec& x) { return Vec(4 * U * x.y() * (h - x.y()) / (h * h), 0); },
                 [](const Vec&) { return 0.0; });
    const double exact = kRho_kg_per_m3 * nu * 4 * U / h * L;
    const double scheme = exact * (1 - 1.0 / (2 * n));
    EXPECT_NEAR(body_force(f, "bottom", kRho_kg_per_m3, nu).viscous_N_per_m.x(), scheme, 1e3 * kEps * exact) << n;
    // the upper wall is dragged along +x as well, by the same amount
    EXPECT_NEAR(body_force(f, "top", kRho_kg_per_m3, nu).viscous_N_per_m.x(), scheme, 1e3 * kEps * exact) << n;
  }
}

TEST(Forces, UnknownPatchIsAnError) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, 2, 2, {"w", "w", "w", "w"})});
  FlowSolver f(m, FlowSettings{}, {{"w", boundary(FlowBoundary::Kind::kWall)}});
  f.initialise([](const Vec&) { return Vec(0, 0); }, [](const Vec&) { return 0.0; });
  EXPECT_THROW(body_force(f, "body", kRho_kg_per_m3, 1e-5), std::invalid_argument);
}

}  // namespace
}  // namespace panto::hifi
