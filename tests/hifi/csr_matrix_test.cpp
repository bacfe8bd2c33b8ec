// The CSR kernels against dense references on a seeded random matrix with the pattern of a
// 5-point stencil (the pressure and momentum matrices' pattern on a structured block).
#include "hifi/linalg/csr_matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>

namespace panto::hifi {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// ni × nj cells, row i + ni j coupled to its four neighbours with random negative values;
// the diagonal is the off-diagonal magnitude sum times (1 + margin): diagonally dominant, so
// Gauss–Seidel converges. The values are not symmetric (a convection-like matrix).
CsrMatrix random_stencil_matrix(int ni, int nj, unsigned seed, double margin = 0.1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(0.5, 2.0);
  CsrMatrix A;
  A.n = ni * nj;
  A.row_start.push_back(0);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      double sum = 0;
      constexpr int kDi[4] = {0, -1, 1, 0}, kDj[4] = {-1, 0, 0, 1};  // columns ascending
      for (int s = 0; s < 4; ++s) {
        const int di = kDi[s], dj = kDj[s];
        if (i + di < 0 || i + di >= ni || j + dj < 0 || j + dj >= nj) continue;
        A.col.push_back(i + di + ni * (j + dj));
        A.val.push_back(-value(rng));
        sum += -A.val.back();
      }
      A.diag.push_back((1 + margin) * sum + 0.1);
      A.row_start.push_back(int(A.col.size()));
    }
  return A;
}

Eigen::MatrixXd dense(const CsrMatrix& A) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(A.n, A.n);
  for (int i = 0; i < A.n; ++i) {
    D(i, i) = A.diag[std::size_t(i)];
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k)
      D(i, A.col[std::size_t(k)]) += A.val[std::size_t(k)];
  }
  return D;
}

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = u(rng);
  return x;
}

// One Gauss–Seidel pass of dense D over the rows in `order`: x_i ← (b_i − Σ_{j≠i} D_ij x_j)/D_ii.
void dense_gauss_seidel(const Eigen::MatrixXd& D, const Eigen::VectorXd& b, const std::vector<int>& order,
                        Eigen::VectorXd& x) {
  for (int i : order) {
    const double off = D.row(i).dot(x) - D(i, i) * x(i);
    x(i) = (b(i) - off) / D(i, i);
  }
}

std::vector<int> lexicographic(int n, bool backward) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) order[std::size_t(t)] = backward ? n - 1 - t : t;
  return order;
}

// Sums of products of a few terms in another order: a few ulps of Σ|a_ij x_j| per row.
double max_scaled_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(CsrMatrix, ProductMatchesTheDenseProduct) {
  const CsrMatrix A = random_stencil_matrix(50, 60, 1);  // 3000 rows: three row chunks
  const Eigen::VectorXd x = random_vector(A.n, 2);
  Eigen::VectorXd y(A.n);
  A.multiply(x.data(), y.data());
  // five terms of magnitude ≤ ~10 per row
  EXPECT_LT(max_scaled_difference(y, dense(A) * x), 100 * kEps);
}

TEST(CsrMatrix, ProductIsTheSameForAnyThreadCount) {
  const CsrMatrix A = random_stencil_matrix(50, 60, 3);
  const Eigen::VectorXd x = random_vector(A.n, 4);
  Eigen::VectorXd y1(A.n), y4(A.n);
  set_solver_threads(1);
  A.multiply(x.data(), y1.data());
  set_solver_threads(4);
  A.multiply(x.data(), y4.data());
  set_solver_threads(1);
  EXPECT_EQ(y1, y4);
}

TEST(CsrMatrix, SymmetricGaussSeidelSweepMatchesADenseSweep) {
  const CsrMatrix A = random_stencil_matrix(12, 9, 5);
  const Eigen::MatrixXd D = dense(A);
  const Eigen::VectorXd b0 = random_vector(A.n, 6), b1 = random_vector(A.n, 7);
  Eigen::VectorXd x0 = random_vector(A.n, 8), x1 = Eigen::VectorXd::Zero(A.n);
  Eigen::VectorXd r0 = x0, r1 = x1;
  for (Eigen::VectorXd* r : {&r0, &r1}) {
    const Eigen::VectorXd& b = r == &r0 ? b0 : b1;
    dense_gauss_seidel(D, b, lexicographic(A.n, false), *r);
    dense_gauss_seidel(D, b, lexicographic(A.n, true), *r);
  }
  GaussSeidelControl one;
  one.max_sweeps = 1;
  const double* b[2] = {b0.data(), b1.data()};
  double* x[2] = {x0.data(), x1.data()};
  EXPECT_EQ(symmetric_gauss_seidel(A, 2, b, x, one), 1);
  EXPECT_LT(max_scaled_difference(x0, r0), 100 * kEps);
  EXPECT_LT(max_scaled_difference(x1, r1), 100 * kEps);
  // one right-hand side alone gives the same as the pair
  Eigen::VectorXd x_single = Eigen::VectorXd::Zero(A.n);
  double* xs[1] = {x_single.data()};
  const double* bs[1] = {b1.data()};
  symmetric_gauss_seidel(A, 1, bs, xs, one);
  EXPECT_EQ(x_single, x1);
}

TEST(CsrMatrix, SymmetricGaussSeidelConvergesToTheDenseSolution) {
  const CsrMatrix A = random_stencil_matrix(12, 9, 9);
  const Eigen::MatrixXd D = dense(A);
  const Eigen::VectorXd b = random_vector(A.n, 10);
  const Eigen::VectorXd exact = D.partialPivLu().solve(b);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  GaussSeidelControl ctl;
  ctl.max_sweeps = 1000;
  ctl.tolerance = 1e-14;
  ctl.drop = 0;
  const double* bp[1] = {b.data()};
  double* xp[1] = {x.data()};
  const int sweeps = symmetric_gauss_seidel(A, 1, bp, xp, ctl);
  EXPECT_LT(sweeps, ctl.max_sweeps);
  // Σ a_P |Δx| ≤ 1e-14 Σ|b| at the stop; the error is that over the contraction gap
  EXPECT_LT(max_scaled_difference(x, exact), 1e-11);
}

// Fixed rows (Dirichlet cells) hold their value; the others solve the rows with the fixed
// values moved to the right-hand side. A floor clips every update from below.
TEST(CsrMatrix, SymmetricGaussSeidelKeepsFixedRowsAndTheFloor) {
  const CsrMatrix A = random_stencil_matrix(8, 8, 11);
  const Eigen::MatrixXd D = dense(A);
  const Eigen::VectorXd b = random_vector(A.n, 12);
  std::vector<char> fixed(std::size_t(A.n), 0);
  std::vector<double> value(std::size_t(A.n), 0.0);
  for (int i = 0; i < A.n; i += 7) {
    fixed[std::size_t(i)] = 1;
    value[std::size_t(i)] = 0.25 * i;
  }
  Eigen::MatrixXd Dr = D;
  Eigen::VectorXd br = b;
  for (int i = 0; i < A.n; ++i)
    if (fixed[std::size_t(i)]) {
      Dr.row(i).setZero();
      Dr(i, i) = 1;
      br(i) = value[std::size_t(i)];
    }
  const Eigen::VectorXd exact = Dr.partialPivLu().solve(br);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  GaussSeidelControl ctl;
  ctl.max_sweeps = 1000;
  ctl.tolerance = 1e-14;
  ctl.drop = 0;
  ctl.fixed = &fixed;
  ctl.fixed_value = &value;
  const double* bp[1] = {b.data()};
  double* xp[1] = {x.data()};
  symmetric_gauss_seidel(A, 1, bp, xp, ctl);
  for (int i = 0; i < A.n; i += 7) EXPECT_EQ(x(i), value[std::size_t(i)]);
  EXPECT_LT(max_scaled_difference(x, exact), 1e-11);

  Eigen::VectorXd y = Eigen::VectorXd::Zero(A.n);
  GaussSeidelControl floored;
  floored.floor = 0.0;
  double* yp[1] = {y.data()};
  symmetric_gauss_seidel(A, 1, bp, yp, floored);
  EXPECT_GE(y.minCoeff(), 0.0);
  EXPECT_GT(y.maxCoeff(), 0.0);
}

// Greedy colouring of a 5-point block is the checkerboard; coloured sweeps equal a dense
// Gauss–Seidel pass over the rows group by group (rows of a group are uncoupled, so their
// order within the group does not matter).
TEST(CsrMatrix, ColouredGaussSeidelMatchesADenseSweepInColourOrder) {
  const CsrMatrix A = random_stencil_matrix(40, 30, 13);  // 1200 rows: more than a chunk
  const Colouring g = greedy_colouring(A);
  ASSERT_EQ(g.groups(), 2);
  std::vector<int> colour(std::size_t(A.n), -1);
  for (int c = 0; c < g.groups(); ++c)
    for (int q = g.group_start[std::size_t(c)]; q < g.group_start[std::size_t(c) + 1]; ++q)
      colour[std::size_t(g.rows[std::size_t(q)])] = c;
  for (int i = 0; i < A.n; ++i)
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k)
      ASSERT_NE(colour[std::size_t(A.col[std::size_t(k)])], colour[std::size_t(i)]) << "row " << i;

  const Eigen::MatrixXd D = dense(A);
  const Eigen::VectorXd b = random_vector(A.n, 14);
  std::vector<double> inv_diag(std::size_t(A.n));
  for (int i = 0; i < A.n; ++i) inv_diag[std::size_t(i)] = 1 / A.diag[std::size_t(i)];
  std::vector<int> backward_order;
  for (int c = g.groups() - 1; c >= 0; --c)
    for (int q = g.group_start[std::size_t(c)]; q < g.group_start[std::size_t(c) + 1]; ++q)
      backward_order.push_back(g.rows[std::size_t(q)]);

  Eigen::VectorXd reference = Eigen::VectorXd::Zero(A.n);
  for (int s = 0; s < 2; ++s) dense_gauss_seidel(D, b, g.rows, reference);
  dense_gauss_seidel(D, b, backward_order, reference);

  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n), x_from_zero = Eigen::VectorXd::Constant(A.n, 7.0);
  coloured_gauss_seidel_sweeps(A, g, inv_diag, b.data(), x.data(), 2, false);
  coloured_gauss_seidel_sweeps(A, g, inv_diag, b.data(), x.data(), 1, true);
  // from_zero: x is taken as zero on entry whatever it holds
  coloured_gauss_seidel_sweeps(A, g, inv_diag, b.data(), x_from_zero.data(), 2, false, true);
  coloured_gauss_seidel_sweeps(A, g, inv_diag, b.data(), x_from_zero.data(), 1, true);
  // b/a_ii against b·(1/a_ii): an ulp per row, carried through three sweeps
  EXPECT_LT(max_scaled_difference(x, reference), 1e3 * kEps);
  EXPECT_EQ(x, x_from_zero);
}

TEST(CsrMatrix, NonsymmetricColouringSeparatesRowsCoupledEitherWay) {
  // A lower-triangular pattern: row i reads row i − 1 only, never the reverse.
  CsrMatrix A;
  A.n = 6;
  A.row_start = {0, 0, 1, 2, 3, 4, 5};
  A.col = {0, 1, 2, 3, 4};
  A.val.assign(5, -1.0);
  A.diag.assign(6, 2.0);
  const Colouring g = greedy_colouring_nonsymmetric(A);
  std::vector<int> colour(6, -1);
  for (int c = 0; c < g.groups(); ++c)
    for (int q = g.group_start[std::size_t(c)]; q < g.group_start[std::size_t(c) + 1]; ++q)
      colour[std::size_t(g.rows[std::size_t(q)])] = c;
  for (int i = 1; i < 6; ++i) EXPECT_NE(colour[std::size_t(i)], colour[std::size_t(i) - 1]) << i;
}

// deterministic_dot sums kRowChunk products at a time and adds the chunks in order: the
// same bits for any thread count, and exactly that summation order.
TEST(CsrMatrix, DeterministicDotSumsChunksInOrder) {
  const int n = 5 * kRowChunk + 123;
  const Eigen::VectorXd a = random_vector(n, 15), b = random_vector(n, 16);
  double reference = 0;
  for (int lo = 0; lo < n; lo += kRowChunk) {
    double s = 0;
    for (int i = lo; i < std::min(n, lo + kRowChunk); ++i) s += a(i) * b(i);
    reference += s;
  }
  set_solver_threads(1);
  const double one = deterministic_dot(a.data(), b.data(), n);
  set_solver_threads(3);
  const double three = deterministic_dot(a.data(), b.data(), n);
  set_solver_threads(1);
  EXPECT_EQ(one, reference);
  EXPECT_EQ(three, reference);
  long double exact = 0;
  for (int i = 0; i < n; ++i) exact += (long double)a(i) * (long double)b(i);
  // recursive summation of n terms of magnitude ≤ 1: error ≤ n ε Σ|a_i b_i|
  EXPECT_NEAR(one, double(exact), n * kEps * a.cwiseAbs().dot(b.cwiseAbs()));
  EXPECT_EQ(deterministic_dot(a.data(), b.data(), 0), 0.0);
}

}  // namespace
}  // namespace panto::hifi
