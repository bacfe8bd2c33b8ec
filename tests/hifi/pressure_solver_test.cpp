#include "hifi/pressure_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

// −∇²p = 2π² sin(πx) sin(πy) on the unit square, p = 0 on the boundary: p = sin(πx) sin(πy).
double poisson_error(int n) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, n, n, {"w", "e", "s", "n"})});
  FaceMatrix A;
  A.resize(m);
  std::vector<double> b(std::size_t(m.n_cells)), x(std::size_t(m.n_cells), 0.0);
  for (int f = 0; f < m.n_faces(); ++f) {
    const double c = m.Sf[std::size_t(f)].squaredNorm() / m.Sf[std::size_t(f)].dot(m.d[std::size_t(f)]);
    A.diag[std::size_t(m.owner[std::size_t(f)])] += c;
    A.diag[std::size_t(m.neighbour[std::size_t(f)])] += c;
    A.off[std::size_t(f)] = -c;
  }
  for (const auto& p : m.patches)
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double dist = (p.Cf[k] - m.C[std::size_t(p.cell[k])]).norm();
      A.diag[std::size_t(p.cell[k])] += p.Sf[k].norm() / dist;
    }
  for (int c = 0; c < m.n_cells; ++c) {
    const auto& C = m.C[std::size_t(c)];
    b[std::size_t(c)] = 2 * kPi * kPi * std::sin(kPi * C.x()) * std::sin(kPi * C.y()) * m.V[std::size_t(c)];
  }
  PressureSolver solver(m, {});
  const LinearSolveReport r = solver.solve(A, b, x, 1e-10);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 30);  // AMG-preconditioned CG: iterations nearly independent of n
  double e = 0;
  for (int c = 0; c < m.n_cells; ++c) {
    const auto& C = m.C[std::size_t(c)];
    e = std::max(e, std::abs(x[std::size_t(c)] - std::sin(kPi * C.x()) * std::sin(kPi * C.y())));
  }
  return e;
}

TEST(PressureSolver, PoissonConvergesAtSecondOrder) {
  const double e1 = poisson_error(16), e2 = poisson_error(32), e3 = poisson_error(64);
  EXPECT_GT(std::log2(e1 / e2), 1.8);
  EXPECT_GT(std::log2(e2 / e3), 1.8);
}

}  // namespace
}  // namespace panto::hifi
