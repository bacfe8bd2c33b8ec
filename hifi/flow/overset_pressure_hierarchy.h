// The overset pressure equation's operator and the multigrid hierarchy behind it, kept from
// step to step and from assembly to assembly.
//
// Per overset assembly the pressure matrix gets receptor rows p_r − Σ w p_d = 0
// (with_overset_rows, scaled by OversetCoarseOperator::scale_receptor_rows), and the pressure
// multigrid takes its coarse levels from the symmetric stand-in of OversetCoarseOperator.
// Setting up that hierarchy costs more than a pressure solve, so it is set up from the
// geometric stand-in and kept through later assemblies that change no cell's type; this class
// holds what keeping it needs: the stand-in it was set up from, the map of that pattern into
// the present stand-in (a kept hierarchy's coarse levels take the present values on the old
// pattern), the count of set-ups that kept their predecessor's aggregates, and after a restart
// the checkpoint's aggregates, so that a restarted run continues bit for bit. It also holds the
// assembled overset pressure matrix and its colouring, which a step's later PISO correctors
// solve with again. FlowSolver owns one and writes its part of the checkpoint through it.
#pragma once

#include <iosfwd>
#include <vector>

#include "hifi/linalg/csr_matrix.h"
#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/linalg/pressure_solver.h"
#include "hifi/overset/overset.h"

namespace panto::hifi {

class OversetPressureHierarchy {
 public:
  /// A new assembly: its stand-in with the geometric coefficients; the assembled matrix is
  /// made again at the next `prepare`.
  void begin_assembly(const Mesh& mesh, const OversetAssembly& a);
  /// Keeps the hierarchy through the new assembly (begin_assembly) or marks it to be set up
  /// again at the next `prepare`. `types_kept`: every cell has the type it had in the previous
  /// assembly. A restarted run first sets up the checkpoint's hierarchy, which the new one
  /// keeps aggregates from as the uninterrupted run's did.
  void follow_assembly(const OversetAssembly& a, int n_cells, bool types_kept, PressureSolver& solver);

  /// What a pressure solve takes: the overset matrix and the coarse levels' values (null: those
  /// of the last solve, whose matrix this one equals).
  struct Operator {
    const CsrMatrix& matrix;
    const CsrMatrix* coarse;
  };
  /// The overset pressure matrix of the symmetric face matrix `A` (its receptor rows scaled),
  /// its colouring, and the hierarchy's values, set up first where it is to be set up again.
  /// A later corrector of a step has the same `A` and keeps all of them (values compared, so
  /// this is exact).
  Operator prepare(const FaceMatrix& A, const RowPattern& rows, const OversetAssembly& a, PressureSolver& solver);
  /// The colouring of the last prepared matrix's pattern.
  const Colouring& colours() const { return colours_; }
  /// Per receptor, the scale of its row (OversetCoarseOperator::receptor_scale).
  const std::vector<double>& receptor_scale() const { return coarse_.receptor_scale(); }
  /// How often the hierarchy was set up.
  long setups() const { return setups_; }
  /// The assembled matrix is made again at the next `prepare`.
  void forget_matrix() { matrix_ready_ = false; }

  /// The checkpoint's section of the hierarchy: the stand-in it was set up from, the count of
  /// set-ups that kept aggregates since the last full one, and the aggregates. A marker 0
  /// without any (`with_preconditioner` false, or no overset assembly yet).
  void save(std::ostream& out, const PressureSolver& solver, bool with_preconditioner) const;
  /// Reads save's section (and the older forms: −1 without aggregates, a count of unused fields).
  /// With a hierarchy in it, the next set-up is the checkpoint's; without, the present one is kept.
  void load(std::istream& in, int n_cells);

 private:
  /// Entries of the present stand-in that source_'s pattern lacks; fills stale_map_.
  long map_stale(const CsrMatrix& S);
  /// The hierarchy of source_ from restart_aggregates_ (a checkpoint's), which it clears.
  void restore(PressureSolver& solver);
  /// The values for the hierarchy's coarse levels: the present stand-in `S` (its values of
  /// this matrix) on the pattern the hierarchy was set up from, which it sets up first if needed.
  const CsrMatrix& coarse_values(const CsrMatrix& S, PressureSolver& solver);
  /// The colouring of `Ao`'s pattern, made again only where the assembly changed it.
  void colour(const CsrMatrix& Ao, const RowPattern& rows, const OversetAssembly& a);

  // the stand-in of the present assembly, and the matrix and colouring made from it
  OversetCoarseOperator coarse_;  ///< the pressure multigrid's stand-in, per assembly
  Colouring colours_;             ///< of the overset pressure matrix's pattern
  CsrMatrix colour_source_;       ///< the pattern colours_ was made for (no values)
  std::vector<int> mesh_colour_;  ///< per cell, a colouring of the mesh's face graph (overset_colouring)
  CsrMatrix work_p_csr_;          ///< the face matrix in rows
  CsrMatrix matrix_;              ///< the overset pressure matrix
  /// The face matrix the overset rows of matrix_ were built from: the next PISO corrector of a
  /// step has the same (rAU is the momentum solve's), and keeps them.
  FaceMatrix matrix_source_;
  bool matrix_ready_ = false;
  // the hierarchy, set up from the stand-in of an assembly, and kept through later assemblies
  // that change no cell's type (follow_assembly)
  CsrMatrix source_;                       ///< the stand-in the pressure hierarchy is set up from
  bool built_ = false;                     ///< the pressure solver holds the hierarchy of source_
  long setups_ = 0;
  static constexpr long kFullSetupEvery = 16;  ///< follow_assembly: one set-up in this many matches afresh
  bool keep_aggregates_ = false;               ///< the next set-up keeps the last one's aggregates
  long patched_setups_ = 0;                    ///< set-ups that kept aggregates since the last full one
  std::vector<std::vector<int>> restart_aggregates_;  ///< load: the aggregates the next set-up uses
  std::vector<int> stale_map_;    ///< per entry of source_: that entry in the present stand-in, −1: none
  bool stale_map_ready_ = false;
  CsrMatrix stale_values_;        ///< the present stand-in's values on source_'s pattern
  std::vector<int> stale_pos_;    // work of map_stale
};

}  // namespace panto::hifi
