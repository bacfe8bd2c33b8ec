#include "hifi/linalg/pressure_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

// −∇²p = 2π² sin(πx) sin(πy) on the unit square, p = 0 on the boundary: p = sin(πx) sin(πy).
double poisson_error(int n) {
  const Mesh m = assemble_mesh({testing::uniform_block(0, 1, 0, 1, n, n, {"w", "e", "s", "n"})});
  const FaceMatrix A = testing::dirichlet_laplacian(m);
  std::vector<double> b(std::size_t(m.n_cells)), x(std::size_t(m.n_cells), 0.0);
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
