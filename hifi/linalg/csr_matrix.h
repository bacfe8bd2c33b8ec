// A square sparse matrix in compressed rows with the diagonal kept apart, the kernels the
// implicit solvers share (product, symmetric Gauss–Seidel), and deterministic parallel sums.
//
// Parallel work is split in fixed chunks of rows (kRowChunk), never by thread: chunk c always
// holds the same rows and partial sums are added in chunk order, so results are bit-identical
// for any number of OpenMP threads. Gauss–Seidel is either multicolour (rows of one colour in
// parallel) or lexicographic and sequential (the transport equations).
#pragma once

#include <limits>
#include <vector>

namespace panto::hifi {

constexpr int kRowChunk = 1024;

/// OpenMP threads for the solver kernels called from this thread from now on.
void set_solver_threads(int threads);

/// Whether a loop of `items` iterations is worth a parallel region: more than `chunk` of them
/// and more than one thread to share them.
bool run_parallel(long items, long chunk = kRowChunk);

/// body(i) for i in [lo, hi), statically scheduled over the solver threads when run_parallel
/// says so, and as a plain loop otherwise. The plain loop matters: an OpenMP region ends in a
/// barrier even with a team of one, and libgomp's barrier is a futex system call; a pressure
/// solve enters a region per colour, level and sweep, some two thousand a step.
template <class Index, class Body>
void parallel_for(Index lo, Index hi, Body&& body, long chunk = kRowChunk) {
  if (run_parallel(long(hi) - long(lo), chunk)) {
#pragma omp parallel for schedule(static)
    for (Index i = lo; i < hi; ++i) body(i);
  } else {
    for (Index i = lo; i < hi; ++i) body(i);
  }
}

struct CsrMatrix {
  int n = 0;
  std::vector<int> row_start;  ///< n + 1 offsets into col/val
  std::vector<int> col;
  std::vector<double> val;     ///< off-diagonal entries
  std::vector<double> diag;

  /// y = A x
  void multiply(const double* x, double* y) const;
  /// The same pattern (n, row_start, col).
  bool same_pattern(const CsrMatrix& o) const { return n == o.n && row_start == o.row_start && col == o.col; }
  /// The same pattern and values, bit for bit.
  bool operator==(const CsrMatrix& o) const { return same_pattern(o) && val == o.val && diag == o.diag; }
};

/// Σ a_i b_i over n values, summed chunk by chunk in a fixed order.
double deterministic_dot(const double* a, const double* b, int n);

struct GaussSeidelControl {
  int max_sweeps = 50;
  double tolerance = 1e-8;  ///< stop when Σ a_P |Δx| ≤ tolerance · Σ |b|
  double drop = 1e-3;       ///< or when the sweep's change fell below drop × the first one's
  double floor = -std::numeric_limits<double>::infinity();  ///< x kept ≥ floor
  const std::vector<char>* fixed = nullptr;         ///< rows held at fixed_value
  const std::vector<double>* fixed_value = nullptr;
};

/// Forward and backward lexicographic sweeps on A x_r = b_r for nrhs right-hand sides sharing A
/// (1 or 2), until a stopping test of `control` holds for all of them; returns the number of
/// sweeps. Sequential (one chunk), so the same for any thread count.
int symmetric_gauss_seidel(const CsrMatrix& A, int nrhs, const double* const* b, double* const* x,
                           const GaussSeidelControl& control);

/// Rows grouped so that no two rows of one group are coupled: Gauss–Seidel updates a group's
/// rows independently (in parallel, and without the row-to-row dependency chain that makes a
/// lexicographic sweep latency-bound).
struct Colouring {
  std::vector<int> group_start;  ///< groups + 1 offsets into rows
  std::vector<int> rows;
  int groups() const { return int(group_start.size()) - 1; }
};

/// Greedy colouring in row order: each row takes the lowest colour none of its coupled rows
/// has. A structured quadrilateral block gets the two colours of a checkerboard.
Colouring greedy_colouring(const CsrMatrix& A);
/// The groups of the rows of each colour (colour[i] in [0, n_colours)), ordered as
/// greedy_colouring orders them.
Colouring colouring_groups(std::vector<int> colour, int n_colours);
/// The same for a matrix whose pattern is not symmetric (overset receptor rows): colours of
/// the pattern of A + Aᵀ, so that no row of a group reads another row of it.
Colouring greedy_colouring_nonsymmetric(const CsrMatrix& A);

/// `sweeps` multicolour Gauss–Seidel sweeps, colours ascending (forward) or descending
/// (backward): a forward sweep followed by a backward one is a symmetric smoother.
/// `inv_diag` holds 1/a_ii. `from_zero`: x is zero on entry, so the first colour of the first
/// sweep is b/a_ii with no products.
void coloured_gauss_seidel_sweeps(const CsrMatrix& A, const Colouring& colours, const std::vector<double>& inv_diag,
                                  const double* b, double* x, int sweeps, bool backward, bool from_zero = false);

}  // namespace panto::hifi
