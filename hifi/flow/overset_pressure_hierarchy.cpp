#include "hifi/flow/overset_pressure_hierarchy.h"

#include <algorithm>
#include <cstdint>
#include <istream>
#include <ostream>

#include "core/binary_io.h"

namespace panto::hifi {

void OversetPressureHierarchy::begin_assembly(const Mesh& mesh, const OversetAssembly& a) {
  coarse_.build(mesh, a);
  matrix_ready_ = false;
  coarse_.fill_geometric(mesh, kOversetLinkFactor);
}

void OversetPressureHierarchy::follow_assembly(const OversetAssembly& a, int n_cells, bool types_kept,
                                               PressureSolver& solver) {
  // The pressure hierarchy is set up from the geometric stand-in (no interpolation weights in
  // it), and set up again only when a cell changes type. An assembly that moved some
  // receptors' donors but left every type as it was keeps the hierarchy: its coarse levels
  // take the new stand-in's values on the old pattern (links to new donors dropped, the
  // diagonals the new ones), and the finest level smooths the true matrix: a set-up at every
  // changed stand-in costs more run time than its few saved pressure iterations. It is not
  // kept through type changes: the holes' rows are aggregated apart, and the iterations grow
  // fast. A guard sets up again once the old pattern lacks more than a tenth of the stand-in's
  // receptor links (docs/overset.md; the numbers in docs/performance_notes.md).
  const CsrMatrix& S = coarse_.matrix();
  stale_map_ready_ = false;
  if (!(S == source_)) {
    const bool renew = !types_kept || source_.n != n_cells ||
                       (!S.same_pattern(source_) && map_stale(S) > std::max(8L, long(a.stencil_cell.size()) / 5));
    // a restarted run: first the hierarchy the checkpoint's step had, which this one's keeps
    // aggregates from as the uninterrupted run's did
    if (renew && !restart_aggregates_.empty()) restore(solver);
    if (renew) {
      // The new set-up keeps the aggregates of the hierarchy it replaces (about half the time of
      // a set-up with its matching: AggregationMultigrid::setup_keeping_aggregates), except
      // every kFullSetupEvery-th, which matches afresh: kept for good, the aggregates drift from
      // what a matching makes and the pressure iterations grow (docs/performance_notes.md).
      keep_aggregates_ = source_.n == n_cells && patched_setups_ + 1 < kFullSetupEvery;
      source_ = S;
      built_ = false;
    }
  }
}

OversetPressureHierarchy::Operator OversetPressureHierarchy::prepare(const FaceMatrix& A, const RowPattern& rows,
                                                                     const OversetAssembly& a,
                                                                     PressureSolver& solver) {
  const bool same_matrix = matrix_ready_ && A.diag == matrix_source_.diag && A.off == matrix_source_.off;
  const CsrMatrix& S = coarse_.matrix();
  CsrMatrix& Ao = matrix_;
  if (!same_matrix) {
    coarse_.fill(A.off, A.diag, kOversetLinkFactor);
    CsrMatrix& Ap = work_p_csr_;
    if (Ap.n != int(A.diag.size())) Ap = rows.matrix();
    Ap.diag = A.diag;
    rows.gather(A.off, A.off, Ap);
    with_overset_rows(Ap, a, Ao);
    coarse_.scale_receptor_rows(Ao);
    matrix_source_.diag = A.diag;
    matrix_source_.off = A.off;
    matrix_ready_ = true;
  }
  // the colouring depends on the pattern alone: again only where the assembly changed it
  if (!same_matrix && !Ao.same_pattern(colour_source_)) colour(Ao, rows, a);
  const CsrMatrix* coarse = same_matrix ? nullptr : &coarse_values(S, solver);
  return {Ao, coarse};
}

void OversetPressureHierarchy::colour(const CsrMatrix& Ao, const RowPattern& rows, const OversetAssembly& a) {
  if (mesh_colour_.empty()) {  // the mesh's face graph, once: its topology does not move
    const Colouring g = greedy_colouring(rows.matrix());
    mesh_colour_.resize(a.type.size());
    for (int q = 0; q < g.groups(); ++q)
      for (int t = g.group_start[std::size_t(q)]; t < g.group_start[std::size_t(q) + 1]; ++t)
        mesh_colour_[std::size_t(g.rows[std::size_t(t)])] = q;
  }
  colours_ = overset_colouring(Ao, a, rows, mesh_colour_);
  colour_source_.n = Ao.n;
  colour_source_.row_start = Ao.row_start;
  colour_source_.col = Ao.col;
}

void OversetPressureHierarchy::restore(PressureSolver& solver) {
  solver.set_overset_operator(source_, restart_aggregates_);
  restart_aggregates_.clear();
  built_ = true;
}

long OversetPressureHierarchy::map_stale(const CsrMatrix& S) {
  const CsrMatrix& H = source_;
  stale_map_.assign(H.col.size(), -1);
  stale_pos_.assign(std::size_t(S.n), -1);
  long found = 0;
  for (int r = 0; r < S.n; ++r) {
    const auto r0 = std::size_t(r), r1 = r0 + 1;
    for (int k = S.row_start[r0]; k < S.row_start[r1]; ++k) stale_pos_[std::size_t(S.col[std::size_t(k)])] = k;
    for (int k = H.row_start[r0]; k < H.row_start[r1]; ++k) {
      const int q = stale_pos_[std::size_t(H.col[std::size_t(k)])];
      stale_map_[std::size_t(k)] = q;
      found += q >= 0;
    }
    for (int k = S.row_start[r0]; k < S.row_start[r1]; ++k) stale_pos_[std::size_t(S.col[std::size_t(k)])] = -1;
  }
  stale_map_ready_ = true;
  return long(S.col.size()) - found;
}

const CsrMatrix& OversetPressureHierarchy::coarse_values(const CsrMatrix& S, PressureSolver& solver) {
  if (!built_) {
    if (!restart_aggregates_.empty()) {
      restore(solver);
    } else {
      solver.set_overset_operator(source_, keep_aggregates_);
      patched_setups_ = keep_aggregates_ ? patched_setups_ + 1 : 0;
      built_ = true;
    }
    keep_aggregates_ = false;
    ++setups_;
  }
  if (S.same_pattern(source_)) return S;
  if (!stale_map_ready_) map_stale(S);
  CsrMatrix& T = stale_values_;
  if (!T.same_pattern(source_)) T = source_;
  T.diag = S.diag;
  for (std::size_t k = 0; k < T.val.size(); ++k) T.val[k] = stale_map_[k] >= 0 ? S.val[std::size_t(stale_map_[k])] : 0.0;
  return T;
}

void OversetPressureHierarchy::save(std::ostream& o, const PressureSolver& solver, bool with_preconditioner) const {
  // (checkpoints before the bordered fringe mass correction held a count of response fields
  // here, which a reader skips; −1 marked the stand-in the pressure hierarchy is set up from,
  // which an overset run's later steps depend on: follow_assembly; −3 marks it with the
  // hierarchy's aggregates, which set-ups that keep them carry from one to the next, and the
  // count of those since the last matching)
  if (source_.n == 0 || !with_preconditioner) {
    binary::write(o, std::int64_t(0));
  } else {
    binary::write(o, std::int64_t(-3));
    binary::write(o, source_.row_start);
    binary::write(o, source_.col);
    binary::write(o, source_.val);
    binary::write(o, source_.diag);
    binary::write(o, std::int64_t(patched_setups_));
    const std::vector<std::vector<int>> agg = built_ ? solver.overset_aggregates() : restart_aggregates_;
    binary::write(o, std::int64_t(agg.size()));
    for (const auto& a : agg) binary::write(o, a);
  }
}

void OversetPressureHierarchy::load(std::istream& i, int n_cells) {
  const auto n = std::size_t(n_cells);
  std::int64_t nq = 0;
  binary::read(i, nq);
  if (nq == -1 || nq == -3) {
    CsrMatrix H;
    H.n = int(n);
    binary::read(i, H.row_start, n + 1);
    binary::read(i, H.col, std::size_t(H.row_start.back()));
    binary::read(i, H.val, H.col.size());
    binary::read(i, H.diag, n);
    std::vector<std::vector<int>> agg;
    if (nq == -3) {
      std::int64_t patched = 0, levels = 0;
      binary::read(i, patched);
      binary::read(i, levels);
      patched_setups_ = long(patched);
      std::size_t rows = n;
      for (std::int64_t l = 0; l < levels; ++l) {
        agg.emplace_back();
        binary::read(i, agg.back(), rows);
        rows = agg.back().empty() ? 0 : std::size_t(*std::max_element(agg.back().begin(), agg.back().end()) + 1);
      }
    }
    // the hierarchy of the checkpoint's step: from its aggregates (bit for bit what the run
    // had), or, from an older checkpoint, matched afresh from the stand-in
    source_ = std::move(H);
    restart_aggregates_ = std::move(agg);
    built_ = false;
    keep_aggregates_ = false;
    stale_map_ready_ = false;
    matrix_ready_ = false;
  } else {
    std::vector<double> unused;
    for (std::int64_t q = 0; q < nq; ++q) binary::read(i, unused, n);
  }
}

}  // namespace panto::hifi
