#include "hifi/flow/sst.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hifi/overset/overset.h"
#include "hifi/flow/scalar_transport.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

// Decay of homogeneous turbulence at rest: with no walls (F1 = 0, β = β2) and no shear,
//   dω/dt = −β2 ω²   → ω = ω0 / (1 + β2 ω0 t)
//   dk/dt = −β* k ω  → k = k0 (1 + β2 ω0 t)^(−β*/β2)
TEST(Sst, DecayOfTurbulenceAtRestMatchesTheClosedForm) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, 8, 8, {"periodic", "periodic", "periodic", "periodic"})});
  FlowSettings s;
  s.dt_s = 0.01;
  s.nu_m2ps = 1e-5;
  FlowSolver flow(m, s, {});
  flow.initialise([](const Vec&) { return Vec::Zero(); }, [](const Vec&) { return 0.0; });
  SstInlet inlet;
  inlet.turbulence_intensity = 0.1;
  inlet.speed_mps = 1.0;
  inlet.length_scale_m = 0.01;
  SstModel sst(m, s.nu_m2ps, {}, inlet);
  sst.initialise();
  const double k0 = inlet.k(), w0 = inlet.omega();
  const SstCoefficients c;
  for (int i = 0; i < 100; ++i) {
    flow.step();
    sst.step(flow);
  }
  const double t = flow.time_s();
  const double w_exact = w0 / (1 + c.beta2 * w0 * t);
  const double k_exact = k0 * std::pow(1 + c.beta2 * w0 * t, -c.beta_star / c.beta2);
  // BDF2 with Δt = 0.01 s and ω0 Δt ≈ 0.7 at the start: 1 % (time discretisation error).
  EXPECT_NEAR(sst.omega()[10] / w_exact, 1.0, 0.01);
  EXPECT_NEAR(sst.k()[10] / k_exact, 1.0, 0.01);
  EXPECT_NEAR(sst.nu_t()[10], sst.k()[10] / sst.omega()[10], 1e-12);  // no shear: ν_t = k/ω
}

TEST(Sst, WallDistanceIsExact) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 2, 0, 1, 4, 4, {"in", "out", "floor", "top"})});
  const auto y = SstModel::wall_distance(m, {"floor"});
  for (int c = 0; c < m.n_cells; ++c) EXPECT_NEAR(y[std::size_t(c)], m.C[std::size_t(c)].y(), 1e-15);
}

// A body grid that moved: the background's distance is to the wall where it is now.
TEST(Sst, WallDistanceFollowsAMovedBodyGrid) {
  const StructuredBlock bg = testing::uniform_block(-2, 2, -2, 2, 16, 16, {"in", "out", "side", "side"}, "bg");
  const StructuredBlock plate = testing::uniform_block(-0.5, 0.5, 0, 0.4, 8, 4, {"overset", "overset", "wall", "overset"}, "plate");
  const CompositeMesh ref = composite_mesh({{bg}, {plate}});
  Mesh mesh = ref.mesh;
  SstModel sst(mesh, 1e-5, {"wall"}, SstInlet{});
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
  X.translation() = Vec(0.25, 0.6);
  move_component(ref.mesh, ref.block_component, 1, X, mesh);
  // distance to the wall segment y = 0.6, 0.25 − 0.5 ≤ x ≤ 0.25 + 0.5
  auto exact = [](const Vec& x) {
    const double px = std::clamp(x.x(), -0.25, 0.75);
    return std::hypot(x.x() - px, x.y() - 0.6);
  };
  const std::vector<double> before = sst.wall_distance();
  sst.update_wall_distance();
  double moved = 0;  // how far the distance at the start is from the right one
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double y = exact(mesh.C[std::size_t(c)]);
    EXPECT_NEAR(sst.wall_distance()[std::size_t(c)], y, 1e-12) << "cell " << c;
    moved = std::max(moved, std::abs(before[std::size_t(c)] - y));
  }
  EXPECT_GT(moved, 0.5);
}

// BDF2 is not positivity-preserving: after a fast fall (xⁿ⁻¹ = 10, xⁿ = 1) its explicit part
// 2xⁿ − ½xⁿ⁻¹ = −3 would take a source-free cell below zero, to the floor. Such cells take the
// Euler step (x stays 1); where the fall is slow (10 → 8) BDF2 gives (4·8 − 10)/3.
TEST(ScalarTransport, BoundedScalarsStayAboveTheFloorAfterAFastFall) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, 4, 4, {"periodic", "periodic", "periodic", "periodic"})});
  const auto n = std::size_t(m.n_cells);
  ScalarTransport x(m, {}, 1e-10);
  std::vector<double> x0(n, 10.0);
  x.initialise(x0);
  const double dt = 0.1;
  const std::vector<double> phi(std::size_t(m.n_faces()), 0.0), gamma(n, 0.0), Su(n, 0.0), none(n, 0.0);
  std::vector<double> Sp(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) Sp[c] = c < n / 2 ? -9.0 / dt : -0.25 / dt;  // Euler: 10 → 1, 10 → 8
  x.step(dt, false, phi, {}, gamma, Su, Sp);
  ASSERT_NEAR(x.values()[0], 1.0, 1e-9);
  ASSERT_NEAR(x.values()[n - 1], 8.0, 1e-9);
  x.step(dt, true, phi, {}, gamma, Su, none);
  EXPECT_NEAR(x.values()[0], 1.0, 1e-9);                  // Euler: unchanged without sources
  EXPECT_NEAR(x.values()[n - 1], (4 * 8.0 - 10) / 3, 1e-9);  // BDF2
}

}  // namespace
}  // namespace panto::hifi
