#include "hifi/linalg/csr_matrix.h"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace panto::hifi {

namespace {
int chunks_of(int n) { return (n + kRowChunk - 1) / kRowChunk; }

// One lexicographic sweep, forward or backward, of row i ← (b_i − Σ a_ij x_j)/a_ii for R
// right-hand sides. Returns Σ a_ii |Δx_i|. Sequential: chunks would make their seams
// block-Jacobi, which on O-grids (cells i fastest) cuts the strong wall-normal coupling of
// the boundary layer every few rings.
template <int R>
double sweep(const CsrMatrix& A, bool backward, const double* const* b, double* const* x, const GaussSeidelControl& ctl) {
  double change = 0;
  for (int t = 0; t < A.n; ++t) {
    const int i = backward ? A.n - 1 - t : t;
    if (ctl.fixed && (*ctl.fixed)[std::size_t(i)]) {
      for (int r = 0; r < R; ++r) x[r][i] = (*ctl.fixed_value)[std::size_t(i)];
      continue;
    }
    double s[R];
    for (int r = 0; r < R; ++r) s[r] = b[r][i];
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int j = A.col[std::size_t(k)];
      const double a = A.val[std::size_t(k)];
      for (int r = 0; r < R; ++r) s[r] -= a * x[r][j];
    }
    const double d = A.diag[std::size_t(i)];
    for (int r = 0; r < R; ++r) {
      const double xn = std::max(ctl.floor, s[r] / d);
      change += std::abs(xn - x[r][i]) * d;
      x[r][i] = xn;
    }
  }
  return change;
}

template <int R>
int symmetric_gauss_seidel_r(const CsrMatrix& A, const double* const* b, double* const* x, const GaussSeidelControl& ctl) {
  double norm = 0;
  for (int r = 0; r < R; ++r)
    for (int i = 0; i < A.n; ++i) norm += std::abs(b[r][i]);
  int sweeps = 0;
  double r0 = -1;
  for (int it = 0; it < ctl.max_sweeps; ++it) {
    double res = sweep<R>(A, false, b, x, ctl);
    res += sweep<R>(A, true, b, x, ctl);
    ++sweeps;
    if (r0 < 0) r0 = std::max(res, 1e-300);
    if (res <= ctl.tolerance * std::max(norm, 1e-300) || res <= ctl.drop * r0) break;
  }
  return sweeps;
}
}  // namespace

void set_solver_threads(int threads) { omp_set_num_threads(threads); }

bool run_parallel(long items, long chunk) { return items > chunk && omp_get_max_threads() > 1; }

void CsrMatrix::multiply(const double* x, double* y) const {
  parallel_for(0, n, [&](int i) {
    double s = diag[std::size_t(i)] * x[i];
    for (int k = row_start[std::size_t(i)]; k < row_start[std::size_t(i) + 1]; ++k)
      s += val[std::size_t(k)] * x[col[std::size_t(k)]];
    y[i] = s;
  });
}

double deterministic_dot(const double* a, const double* b, int n) {
  const int nc = chunks_of(n);
  std::vector<double> partial(std::size_t(nc), 0.0);
  parallel_for(0, nc, [&](int c) {
    const int lo = c * kRowChunk, hi = std::min(n, lo + kRowChunk);
    double s = 0;
    for (int i = lo; i < hi; ++i) s += a[i] * b[i];
    partial[std::size_t(c)] = s;
  }, 1);
  double s = 0;
  for (double p : partial) s += p;
  return s;
}

int symmetric_gauss_seidel(const CsrMatrix& A, int nrhs, const double* const* b, double* const* x,
                           const GaussSeidelControl& ctl) {
  return nrhs == 2 ? symmetric_gauss_seidel_r<2>(A, b, x, ctl) : symmetric_gauss_seidel_r<1>(A, b, x, ctl);
}


Colouring greedy_colouring(const CsrMatrix& A) {
  std::vector<int> colour(std::size_t(A.n), -1);
  std::vector<int> used;  // used[c] == i: colour c taken by a neighbour of row i
  int n_colours = 0;
  for (int i = 0; i < A.n; ++i) {
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int c = colour[std::size_t(A.col[std::size_t(k)])];
      if (c >= 0) used[std::size_t(c)] = i;
    }
    int c = 0;
    while (c < n_colours && used[std::size_t(c)] == i) ++c;
    if (c == n_colours) {
      ++n_colours;
      used.push_back(-1);
    }
    colour[std::size_t(i)] = c;
  }
  return colouring_groups(std::move(colour), n_colours);
}

Colouring colouring_groups(std::vector<int> colour, int n_colours) {
  // Order the groups: the largest first (a sweep from zero skips its products) and the
  // second largest last (its rows have no residual after a forward sweep, which the
  // restriction skips); the small groups that receptor rows add in between.
  std::vector<int> size(std::size_t(n_colours), 0);
  std::vector<int> order(static_cast<std::size_t>(n_colours));
  for (int c : colour) ++size[std::size_t(c)];
  for (int c = 0; c < n_colours; ++c) order[std::size_t(c)] = c;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[std::size_t(a)] > size[std::size_t(b)]; });
  if (n_colours > 2) std::rotate(order.begin() + 1, order.begin() + 2, order.end());
  std::vector<int> rank(static_cast<std::size_t>(n_colours));
  for (int r = 0; r < n_colours; ++r) rank[std::size_t(order[std::size_t(r)])] = r;
  for (int& c : colour) c = rank[std::size_t(c)];
  Colouring g;
  g.group_start.assign(std::size_t(n_colours) + 1, 0);
  for (int c : colour) ++g.group_start[std::size_t(c) + 1];
  for (int c = 0; c < n_colours; ++c) g.group_start[std::size_t(c) + 1] += g.group_start[std::size_t(c)];
  const int n = int(colour.size());
  g.rows.resize(std::size_t(n));
  std::vector<int> fill(g.group_start.begin(), g.group_start.end() - 1);
  for (int i = 0; i < n; ++i) g.rows[std::size_t(fill[std::size_t(colour[std::size_t(i)])]++)] = i;
  return g;
}

Colouring greedy_colouring_nonsymmetric(const CsrMatrix& A) {
  // rows of Aᵀ appended to those of A (duplicates do no harm to the colouring)
  CsrMatrix G;
  G.n = A.n;
  std::vector<int> count(std::size_t(A.n), 0);
  for (int i = 0; i < A.n; ++i) count[std::size_t(i)] += A.row_start[std::size_t(i) + 1] - A.row_start[std::size_t(i)];
  for (int c : A.col) ++count[std::size_t(c)];
  G.row_start.assign(std::size_t(A.n) + 1, 0);
  for (int i = 0; i < A.n; ++i) G.row_start[std::size_t(i) + 1] = G.row_start[std::size_t(i)] + count[std::size_t(i)];
  G.col.resize(std::size_t(G.row_start.back()));
  std::vector<int> fill(G.row_start.begin(), G.row_start.end() - 1);
  for (int i = 0; i < A.n; ++i)
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int j = A.col[std::size_t(k)];
      G.col[std::size_t(fill[std::size_t(i)]++)] = j;
      G.col[std::size_t(fill[std::size_t(j)]++)] = i;
    }
  return greedy_colouring(G);
}

void coloured_gauss_seidel_sweeps(const CsrMatrix& A, const Colouring& g, const std::vector<double>& inv_diag,
                                  const double* b, double* x, int sweeps, bool backward, bool from_zero) {
  const int G = g.groups();
  for (int s = 0; s < sweeps; ++s)
    for (int t = 0; t < G; ++t) {
      const int c = backward ? G - 1 - t : t;
      const int lo = g.group_start[std::size_t(c)], hi = g.group_start[std::size_t(c) + 1];
      if (from_zero && s == 0 && t == 0) {  // all neighbours still zero
        parallel_for(lo, hi, [&](int q) {
          const int i = g.rows[std::size_t(q)];
          x[i] = b[i] * inv_diag[std::size_t(i)];
        });
        continue;
      }
      parallel_for(lo, hi, [&](int q) {
        const int i = g.rows[std::size_t(q)];
        double r = b[i];
        for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k)
          r -= A.val[std::size_t(k)] * x[A.col[std::size_t(k)]];
        x[i] = r * inv_diag[std::size_t(i)];
      });
    }
}

}  // namespace panto::hifi
