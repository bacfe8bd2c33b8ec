// Aggregation multigrid for the pressure equation: a symmetric, diagonally dominant matrix with
// non-positive off-diagonals (the two-point Laplacian ∇·(rAU ∇p) of any face-based mesh).
//
// Method (unsmoothed aggregation, the family of OpenFOAM's GAMG and Notay's AGMG):
//  - Coarsening: per level, two passes of pairwise matching (each cell paired with its most
//    strongly coupled free neighbour, largest −a_ij; by default only where that coupling is
//    also the neighbour's strongest: locally dominant pairs), so aggregates hold about four
//    cells and follow the strong direction of stretched boundary-layer cells. With compact_aggregates
//    the second pass weighs each coupling by the square of the number of fine couplings it
//    sums, so that only clearly stretched cells (aspect ratio above about 2.8) make strips.
//    Aggregates depend only on the matrix given to `setup`; they are kept for every later
//    matrix with the same sparsity
//    (the pressure matrix of a fixed mesh changes in its values only, through 1/a_P).
//  - Coarse matrices: Galerkin products A_c = Pᵀ A P with piecewise-constant P, i.e. sums of
//    fine entries; redone by `update_values` in one pass over the fine entries (no set-up).
//  - Cycle: a V-cycle with forward multicolour Gauss–Seidel before and backward after the
//    coarse correction (a symmetric preconditioner, as conjugate gradients needs), a dense
//    Cholesky solve on the coarsest level. Multicolour sweeps parallelise and avoid the
//    row-to-row dependency of lexicographic ones; red–black is the classic smoother of the
//    five-point Laplacian (Trottenberg, Oosterlee & Schüller, "Multigrid", 2001, §2.1).
//    Piecewise-constant prolongation under-corrects smooth errors (Braess 1995; Notay 2010,
//    "An aggregation-based algebraic multigrid method", ETNA 37): an over-correction factor
//    (settings) or the K-cycle make up for it.
//
// Range: symmetric positive-definite M-matrices (a Dirichlet row or a pinned cell somewhere).
// Overset receptor rows (non-symmetric) are smoothed on the finest level through
// set_fine_operator; the coarse levels come from a symmetric stand-in (OversetCoarseOperator).
// Rows without couplings (overset holes) share one aggregate.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "hifi/linalg/csr_matrix.h"

namespace panto::hifi {

struct MultigridSettings {
  int coarsest_cells = 200;          ///< at or below this size the level is solved directly
  int pre_sweeps = 1;                ///< forward Gauss–Seidel sweeps before the coarse correction
  int post_sweeps = 1;               ///< backward sweeps after it
  /// Factor on the coarse-grid correction. Above 1 it can save iterations on moderate grids,
  /// but it can make the cycle an indefinite preconditioner on extreme stretching (the
  /// paper's square cylinder, first cell 1.7e-6 D, diverges with 1.6; docs/performance_notes.md),
  /// so the default is 1.
  double correction_scale = 1.0;
  int max_levels = 30;
  bool k_cycle = false;              ///< Krylov-accelerated coarse levels (nonlinear: needs flexible CG)
  /// The second matching pass of each level weighs a coupling between two pairs by the square
  /// of the number of fine couplings summed into it, so that side-by-side pairs (two fine
  /// faces) make a 2 × 2 aggregate unless the pairs in line (one face) couple 8 times as
  /// strongly (an aspect ratio of about 2.8). Without it, the Galerkin sums make 4 × 1 strips
  /// wherever the aspect ratio exceeds √2, and on stretched grids most aggregates were strips
  /// (tests/hifi/multigrid_test.cpp, `CompactAggregatesConvergeFasterOnStretchedGrids`).
  bool compact_aggregates = false;
  /// Each matching pass pairs cells by locally dominant couplings (both cells' strongest
  /// eligible free neighbour is the other), not greedily in index order. On stretched
  /// tensor-product grids the greedy order set every row's pairs off by the row's own phase,
  /// and the next pass laid its strips like bricks: denser coarse matrices than dominant pairs
  /// make, which also take fewer iterations (tests/hifi/multigrid_test.cpp, `DominantMatching*`).
  bool dominant_matching = true;
};

/// Work storage of coarse_pattern (multigrid.cpp).
struct PatternScratch {
  std::vector<int> member_start, members, fill, mark, pos;
};
/// Work storage of the locally dominant matching (multigrid.cpp).
struct MatchingScratch {
  std::vector<int> cand, queue;
  std::vector<int> floor, entry;  ///< per row its eligibility threshold, per entry its strength, in steps
};
/// Work storage of AggregationMultigrid::setup, kept so that repeated set-ups allocate nothing.
struct SetupScratch {
  std::vector<int> agg1, agg2, slot1;
  std::vector<int> carry, next_carry;   ///< setup_keeping_aggregates: per row its old row
  std::vector<char> old_free, now_free;  ///< setup_keeping_aggregates: rows without couplings
  MatchingScratch matching;
  std::vector<double> pair_weight;  ///< compact_aggregates: per pair-matrix entry, (fine couplings in it)²
  CsrMatrix pairs;
  PatternScratch pattern;
};

class AggregationMultigrid {
 public:
  explicit AggregationMultigrid(MultigridSettings settings = {}) : s_(settings) {}

  /// Builds the aggregates from A (pattern and values) and the coarse matrices.
  void setup(const CsrMatrix& A);
  /// Set-up for a matrix that differs from the last set-up's in the couplings of a few rows (an
  /// overset stand-in after some cells changed type): each level keeps its aggregates; rows
  /// that lost all couplings join the level's aggregate of uncoupled rows, rows that gained
  /// some join the aggregate of their most strongly coupled neighbour (or make one of their
  /// own), and the coarse matrices, colourings and the coarsest factor are made anew. No
  /// matching: about half the time of `setup`. Without an earlier set-up of A's size, `setup`.
  void setup_keeping_aggregates(const CsrMatrix& A);
  /// The aggregates of each level but the coarsest (cell → cell of the next level): with the
  /// set-up matrix, all a hierarchy is made of.
  std::vector<std::vector<int>> aggregates() const;
  /// The hierarchy of A with the given aggregates (aggregates() of an earlier hierarchy of A):
  /// the same levels, bit for bit, without a matching (a restarted run's preconditioner).
  /// Throws std::invalid_argument if they do not fit A.
  void setup_with_aggregates(const CsrMatrix& A, const std::vector<std::vector<int>>& aggregates);
  /// New values with the sparsity of the `setup` matrix: recomputes the coarse matrices only.
  void update_values(const CsrMatrix& A);
  /// z = M⁻¹ r: one V-cycle from a zero guess.
  void apply(const double* r, double* z);
  /// Smooths and forms residuals on the finest level with `A` instead of the set-up matrix
  /// (null: no override): for a non-symmetric operator that differs from the set-up matrix in
  /// a few rows (overset receptors), whose coarse levels still come from the symmetric one.
  /// The cycle is then not symmetric. With `colours` (groups of which no row reads another:
  /// overset_colouring or greedy_colouring_nonsymmetric of A's pattern) the sweeps are
  /// multicolour, otherwise sequential lexicographic.
  /// `refresh` false: A and `colours` are those of the last call with refresh, unchanged, and
  /// what the sweeps derive from them is kept.
  void set_fine_operator(const CsrMatrix* A, const Colouring* colours = nullptr, bool refresh = true);

  int levels() const { return int(levels_.size()); }
  /// Unknowns on each level, finest first.
  std::vector<int> level_sizes() const;
  /// Off-diagonal entries per row on each level, finest first: the coarse levels' cost per
  /// unknown (4 on a regular five-point coarse grid).
  std::vector<double> level_entries_per_row() const;
  bool ready() const { return !levels_.empty(); }
  bool nonlinear() const { return s_.k_cycle; }

 private:
  struct Level {
    CsrMatrix A;
    std::vector<int> agg;   ///< cell → cell of the next level
    std::vector<int> slot;  ///< per off-diagonal entry: its entry in the next level, −1 = inside one aggregate
    std::vector<int> member_start, members;  ///< the cells of each aggregate of the next level
    /// the same without the rows of the last colour, whose residual a forward sweep leaves zero
    std::vector<int> residual_start, residual_members;
    std::vector<double> x, b;
    std::vector<double> kb, v1, v2, w1, w2;  // K-cycle work
    Colouring colours;
    std::vector<double> inv_diag;
  };
  void finish_setup();  ///< members, colourings, residual rows, diagonals and work of the levels built
  void cycle(std::size_t l);
  void krylov_coarse_solve(std::size_t l);
  void factor_coarsest();
  void ensure_fine_colouring();  ///< the finest level's colours and residual rows, on first need
  void residual_rows(const Colouring& g, const std::vector<int>& member_start, const std::vector<int>& members, int nc,
                     std::vector<int>& start, std::vector<int>& rows);

  MultigridSettings s_;
  std::vector<Level> levels_;
  SetupScratch scratch_;                  // set-up work, kept for the next set-up
  std::vector<char> residual_scratch_;
  bool fine_colours_ready_ = false;
  const CsrMatrix* fine_override_ = nullptr;
  const Colouring* fine_colours_ = nullptr;
  std::vector<double> fine_inv_diag_;
  std::vector<int> fine_residual_start_, fine_residual_members_;  // residual_rows of the override's colours
  Eigen::LLT<Eigen::MatrixXd> coarse_llt_;
};

}  // namespace panto::hifi
