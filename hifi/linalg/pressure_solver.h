// The pressure-equation solver: a symmetric matrix on the mesh's face graph solved by
// conjugate gradients preconditioned with one multigrid cycle, warm-started from the last
// pressure; the overset matrix by flexible GMRES with the same multigrid. The preconditioner
// is the aggregation multigrid of multigrid.h: its aggregates are built once from the mesh and
// kept; each later solve only sums the new values into the coarse matrices.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/grid/mesh.h"

namespace panto::hifi {

/// A = diag + off-diagonal entries a_PN = a_NP, one per internal face: (A x)_P = diag_P x_P +
/// Σ_faces off_f x_other.
struct FaceMatrix {
  std::vector<double> diag;
  std::vector<double> off;
  void resize(const Mesh& m) {
    diag.assign(std::size_t(m.n_cells), 0.0);
    off.assign(std::size_t(m.n_faces()), 0.0);
  }
  /// y = A x
  void multiply(const Mesh& m, const std::vector<double>& x, std::vector<double>& y) const;
};

struct LinearSolveReport {
  int iterations = 0;
  double initial_residual = 0;  ///< ‖b − A x0‖ / ‖b‖ (0 when b = 0)
  double final_residual = 0;    ///< relative to ‖b‖
  bool converged = false;
  double setup_s = 0, solve_s = 0;
};

enum class PressurePreconditioner { kAggregationMultigrid };

struct PressureSolverSettings {
  double tolerance = 1e-8;      ///< relative residual of the final corrector
  int max_iterations = 200;
  PressurePreconditioner preconditioner = PressurePreconditioner::kAggregationMultigrid;
  /// Multigrid only: Krylov-accelerated coarse levels (flexible CG outside). Iterations stay
  /// flat with grid size where the plain V-cycle's grow (tests/hifi/multigrid_test.cpp).
  bool k_cycle = true;
  /// Multigrid only: MultigridSettings::compact_aggregates. Case files choose it by grid type
  /// (`solver.pressure_aggregation`: "compact" on single grids, "strongest" on overset grids;
  /// HifiCase::from_config).
  bool compact_aggregates = false;
  /// Multigrid only: MultigridSettings::dominant_matching (`solver.pressure_matching`).
  bool dominant_matching = true;
};

class PressureSolver {
 public:
  PressureSolver(const Mesh& mesh, PressureSolverSettings settings);
  ~PressureSolver();
  PressureSolver(const PressureSolver&) = delete;
  PressureSolver& operator=(const PressureSolver&) = delete;

  /// Solves A x = b from the initial guess in x. `relative_tolerance` ≤ 0 uses the settings'.
  LinearSolveReport solve(const FaceMatrix& A, const std::vector<double>& b, std::vector<double>& x,
                          double relative_tolerance = 0);

  /// Sets up the hierarchy of the overset solve from the symmetric stand-in `coarse_pattern`
  /// (OversetCoarseOperator, geometric values). Its aggregates depend on that matrix alone:
  /// a restarted run that sets up from the stand-in its checkpoint holds continues with the
  /// preconditioner it had (FlowSolver::save).
  /// `keep_aggregates`: AggregationMultigrid::setup_keeping_aggregates of the hierarchy set up
  /// last (a stand-in after cells changed type); otherwise a set-up with its own matching.
  void set_overset_operator(const CsrMatrix& coarse_pattern, bool keep_aggregates = false);
  /// The overset hierarchy's aggregates, and a hierarchy of the stand-in made with given ones
  /// (a restarted run: AggregationMultigrid::setup_with_aggregates).
  std::vector<std::vector<int>> overset_aggregates() const;
  void set_overset_operator(const CsrMatrix& coarse_pattern, const std::vector<std::vector<int>>& aggregates);

  /// Solves A x = b for the non-symmetric overset matrix A (receptor rows, scaled by
  /// OversetCoarseOperator::scale_receptor_rows), by restarted flexible GMRES (Saad 1993)
  /// right-preconditioned with one multigrid cycle per iteration (the K-cycle where
  /// `k_cycle`: flexible GMRES takes a nonlinear preconditioner). The cycle smooths A itself
  /// on the finest level and takes its coarse levels from `coarse_source`, the stand-in of
  /// set_overset_operator with this matrix's values; null: A, its stand-in and `colours` are
  /// those of the last call (a later PISO corrector of the same step), and the coarse levels
  /// and the smoother's set-up are kept. `colours` (overset_colouring of A) makes
  /// the finest sweeps multicolour; without, they are lexicographic.
  ///
  /// With a `border`, m extra unknowns λ join the system: A x + Σ_j λ_j b_j = b and
  /// c_kᵀ x = g_k (b_j, c_k sparse), a bordered matrix that flexible GMRES solves as it is,
  /// preconditioned by the multigrid for x and λ_k ≈ r_k / scale_k. x then holds n + m values,
  /// the cells' first. (The overset fringe mass correction: λ_j offsets the receptor rows of
  /// component j, c_k is its fringe defect; docs/overset.md.)
  struct Border {
    std::vector<std::vector<std::pair<int, double>>> column;  ///< b_j
    std::vector<std::vector<std::pair<int, double>>> row;     ///< c_k
    std::vector<double> rhs;                                  ///< g_k
    std::vector<double> scale;                                ///< size of c_kᵀ A⁻¹ b_k, roughly
  };
  LinearSolveReport solve_nonsymmetric(const CsrMatrix& A, const CsrMatrix* coarse_source, const std::vector<double>& b,
                                       std::vector<double>& x, double relative_tolerance = 0,
                                       const Border* border = nullptr, const Colouring* colours = nullptr);

 private:
  bool begin_multigrid_solve(const FaceMatrix& P, const std::vector<double>& b, std::vector<double>& x,
                             double relative_tolerance, LinearSolveReport& rep, double& tol, double& bnorm);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace panto::hifi
