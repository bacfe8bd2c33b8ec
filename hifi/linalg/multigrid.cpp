#include "hifi/linalg/multigrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace panto::hifi {

namespace {

// One pass of pairwise matching: each free cell, in index order, is paired with its free
// neighbour of strongest coupling (largest −a_ij, times weight[k] where given); cells whose
// free neighbours are all weak (below a quarter of the row's strongest coupling) or taken
// stay alone, and rows without any coupling share one aggregate. Returns the number
// of aggregates; agg[i] is cell i's aggregate.
int pairwise_matching(const CsrMatrix& A, std::vector<int>& agg, const std::vector<double>* weight = nullptr) {
  const auto strength = [&](int k) {
    return weight ? -A.val[std::size_t(k)] * (*weight)[std::size_t(k)] : -A.val[std::size_t(k)];
  };
  agg.assign(std::size_t(A.n), -1);
  int n_agg = 0;
  int uncoupled = -1;  // the one aggregate of all rows without couplings
  for (int i = 0; i < A.n; ++i) {
    if (agg[std::size_t(i)] >= 0) continue;
    double strongest = 0;
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k)
      strongest = std::max(strongest, strength(k));
    if (strongest == 0) {
      // An identity row (an overset hole): left alone it would stay a singleton down to the
      // coarsest level, whose dense factor grows with their number.
      if (uncoupled < 0) uncoupled = n_agg++;
      agg[std::size_t(i)] = uncoupled;
      continue;
    }
    int best = -1;
    double best_a = 0.25 * strongest;
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int j = A.col[std::size_t(k)];
      if (j == i || agg[std::size_t(j)] >= 0) continue;
      const double a = strength(k);
      if (a > best_a) {
        best_a = a;
        best = j;
      }
    }
    agg[std::size_t(i)] = n_agg;
    if (best >= 0) agg[std::size_t(best)] = n_agg;
    ++n_agg;
  }
  return n_agg;
}

// One pass of locally dominant matching (Preis 1999; Manne & Bisseling 2008): each free cell
// proposes to its strongest eligible free neighbour (strength and eligibility as in
// pairwise_matching: at least a quarter of the row's strongest coupling), two cells that
// propose to each other are paired, and a cell whose choice was taken proposes again. The
// strengths are compared in steps of 0.8–1.6 % (the leading bits of the floating-point
// number), ties by the smaller index, so that the order of the couplings is strict and
// repeats wherever the grid does: on a tensor-product grid every row pairs from the same
// strongest coupling outwards, where the greedy pass in index order set each row's phase by
// wherever it reached the row's first free cell and laid the 4 × 1 strips of the next pass
// like bricks (six coarse neighbours instead of four). Returns the number of aggregates;
// cells left without a partner stay alone.
int dominant_matching(const CsrMatrix& A, std::vector<int>& agg, MatchingScratch& w,
                      const std::vector<double>* weight = nullptr) {
  constexpr int kNone = std::numeric_limits<int>::min();
  // the exponent and the leading six bits of the mantissa: monotone in a, steps of 1/64 of a
  // binade; a quarter of a is exactly 128 steps lower
  const auto step = [](double a) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &a, sizeof bits);
    return a > 0 ? int(bits >> 46) : kNone;
  };
  agg.assign(std::size_t(A.n), -1);
  w.cand.assign(std::size_t(A.n), -1);
  w.floor.resize(std::size_t(A.n));
  w.entry.resize(A.col.size());
  int n_agg = 0;
  int uncoupled = -1;  // the one aggregate of all rows without couplings
  for (int i = 0; i < A.n; ++i) {
    int strongest = kNone;
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const double a = weight ? -A.val[std::size_t(k)] * (*weight)[std::size_t(k)] : -A.val[std::size_t(k)];
      const int q = step(a);
      w.entry[std::size_t(k)] = q;
      strongest = std::max(strongest, q);
    }
    if (strongest == kNone) {
      if (uncoupled < 0) uncoupled = n_agg++;
      agg[std::size_t(i)] = uncoupled;
      w.floor[std::size_t(i)] = kNone;
    } else {
      w.floor[std::size_t(i)] = strongest - 128;
    }
  }
  const auto proposal = [&](int i) {  // the strongest eligible free neighbour of i, −1: none
    int best = -1;
    int best_step = kNone;
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int j = A.col[std::size_t(k)];
      const int q = w.entry[std::size_t(k)];
      if (j == i || agg[std::size_t(j)] >= 0 || q <= w.floor[std::size_t(i)]) continue;
      if (best < 0 || q > best_step || (q == best_step && j < best)) {
        best_step = q;
        best = j;
      }
    }
    return best;
  };
  w.queue.clear();
  const auto pair_up = [&](int i, int j) {
    agg[std::size_t(i)] = agg[std::size_t(j)] = n_agg++;
    w.queue.push_back(i);
    w.queue.push_back(j);
  };
  for (int i = 0; i < A.n; ++i)
    if (agg[std::size_t(i)] < 0) w.cand[std::size_t(i)] = proposal(i);
  for (int i = 0; i < A.n; ++i) {
    const int j = w.cand[std::size_t(i)];
    if (agg[std::size_t(i)] < 0 && j >= 0 && agg[std::size_t(j)] < 0 && w.cand[std::size_t(j)] == i) pair_up(i, j);
  }
  for (std::size_t q = 0; q < w.queue.size(); ++q) {  // the neighbours of the cells just paired
    const int v = w.queue[q];
    for (int k = A.row_start[std::size_t(v)]; k < A.row_start[std::size_t(v) + 1]; ++k) {
      const int u = A.col[std::size_t(k)];
      if (u == v || agg[std::size_t(u)] >= 0 || w.cand[std::size_t(u)] != v) continue;
      const int t = proposal(u);
      w.cand[std::size_t(u)] = t;
      if (t >= 0 && w.cand[std::size_t(t)] == u) pair_up(u, t);
    }
  }
  for (int i = 0; i < A.n; ++i)
    if (agg[std::size_t(i)] < 0) agg[std::size_t(i)] = n_agg++;
  return n_agg;
}

// Pattern of the Galerkin coarse matrix for aggregates `agg` (n_coarse of them) and the slot
// of every fine off-diagonal entry in it, into C (its storage reused). Rows list their columns
// in order of discovery, which depends only on the fine pattern: the hierarchy is
// deterministic. `w` is scratch kept between calls.
void coarse_pattern(const CsrMatrix& A, const std::vector<int>& agg, int n_coarse, std::vector<int>& slot,
                    CsrMatrix& C, PatternScratch& w) {
  w.member_start.assign(std::size_t(n_coarse) + 1, 0);
  w.members.resize(std::size_t(A.n));
  for (int i = 0; i < A.n; ++i) ++w.member_start[std::size_t(agg[std::size_t(i)]) + 1];
  for (int I = 0; I < n_coarse; ++I) w.member_start[std::size_t(I) + 1] += w.member_start[std::size_t(I)];
  w.fill.assign(w.member_start.begin(), w.member_start.end() - 1);
  for (int i = 0; i < A.n; ++i) w.members[std::size_t(w.fill[std::size_t(agg[std::size_t(i)])]++)] = i;
  C.n = n_coarse;
  C.row_start.assign(std::size_t(n_coarse) + 1, 0);
  C.diag.assign(std::size_t(n_coarse), 0.0);
  C.col.clear();
  slot.assign(A.col.size(), -1);
  w.mark.assign(std::size_t(n_coarse), -1);
  w.pos.assign(std::size_t(n_coarse), 0);
  for (int I = 0; I < n_coarse; ++I) {
    for (int m = w.member_start[std::size_t(I)]; m < w.member_start[std::size_t(I) + 1]; ++m) {
      const int i = w.members[std::size_t(m)];
      for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
        const int J = agg[std::size_t(A.col[std::size_t(k)])];
        if (J == I) continue;
        if (w.mark[std::size_t(J)] != I) {
          w.mark[std::size_t(J)] = I;
          w.pos[std::size_t(J)] = int(C.col.size());
          C.col.push_back(J);
        }
        slot[std::size_t(k)] = w.pos[std::size_t(J)];
      }
    }
    C.row_start[std::size_t(I) + 1] = int(C.col.size());
  }
  C.val.assign(C.col.size(), 0.0);
}

void galerkin_values(const CsrMatrix& A, const std::vector<int>& agg, const std::vector<int>& slot, CsrMatrix& C) {
  std::fill(C.diag.begin(), C.diag.end(), 0.0);
  std::fill(C.val.begin(), C.val.end(), 0.0);
  for (int i = 0; i < A.n; ++i) {
    const auto I = std::size_t(agg[std::size_t(i)]);
    C.diag[I] += A.diag[std::size_t(i)];
    for (int k = A.row_start[std::size_t(i)]; k < A.row_start[std::size_t(i) + 1]; ++k) {
      const int s = slot[std::size_t(k)];
      if (s < 0)
        C.diag[I] += A.val[std::size_t(k)];
      else
        C.val[std::size_t(s)] += A.val[std::size_t(k)];
    }
  }
}

}  // namespace

// After a forward multicolour sweep the rows of the last colour satisfy their equations
// exactly (they were updated last, from neighbours of other colours that did not change
// since), so the restricted residual needs only the other rows: half of them on a
// checkerboard. The members of each of the nc aggregates without those rows.
void AggregationMultigrid::residual_rows(const Colouring& g, const std::vector<int>& member_start,
                                         const std::vector<int>& members, int nc, std::vector<int>& start,
                                         std::vector<int>& rows) {
  std::vector<char>& last = residual_scratch_;
  last.assign(members.size(), 0);
  if (s_.pre_sweeps > 0 && g.groups() > 1)
    for (int q = g.group_start[std::size_t(g.groups() - 1)]; q < g.group_start[std::size_t(g.groups())]; ++q)
      last[std::size_t(g.rows[std::size_t(q)])] = 1;
  start.assign(std::size_t(nc) + 1, 0);
  rows.clear();
  for (int I = 0; I < nc; ++I) {
    for (int m = member_start[std::size_t(I)]; m < member_start[std::size_t(I) + 1]; ++m)
      if (!last[std::size_t(members[std::size_t(m)])]) rows.push_back(members[std::size_t(m)]);
    start[std::size_t(I) + 1] = int(rows.size());
  }
}

void AggregationMultigrid::setup(const CsrMatrix& A) {
  // The levels of an earlier set-up are reused, storage and all: an overset run sets up a
  // hierarchy per assembly, and fresh allocations cost it page faults and zeroing.
  std::size_t nl = 1;
  if (levels_.empty()) levels_.emplace_back();
  levels_[0].A = A;
  SetupScratch& w = scratch_;
  while (levels_[nl - 1].A.n > s_.coarsest_cells && int(nl) < s_.max_levels) {
    Level& fine = levels_[nl - 1];
    // two matching passes: the first on the fine matrix, the second on the matrix of pairs
    const bool ldm = s_.dominant_matching;
    const int n1 = ldm ? dominant_matching(fine.A, w.agg1, w.matching) : pairwise_matching(fine.A, w.agg1);
    coarse_pattern(fine.A, w.agg1, n1, w.slot1, w.pairs, w.pattern);
    galerkin_values(fine.A, w.agg1, w.slot1, w.pairs);
    if (s_.compact_aggregates) {
      w.pair_weight.assign(w.pairs.val.size(), 0.0);
      for (std::size_t k = 0; k < w.slot1.size(); ++k)
        if (w.slot1[k] >= 0) w.pair_weight[std::size_t(w.slot1[k])] += 1.0;
      for (double& q : w.pair_weight) q *= q;
    }
    const std::vector<double>* weight = s_.compact_aggregates ? &w.pair_weight : nullptr;
    const int n2 = ldm ? dominant_matching(w.pairs, w.agg2, w.matching, weight)
                       : pairwise_matching(w.pairs, w.agg2, weight);
    fine.agg.resize(w.agg1.size());
    for (std::size_t i = 0; i < w.agg1.size(); ++i) fine.agg[i] = w.agg2[std::size_t(w.agg1[i])];
    if (n2 > 0.9 * fine.A.n) {  // coarsening stalled (no strong couplings left)
      fine.agg.clear();
      break;
    }
    if (levels_.size() == nl) levels_.emplace_back();  // (may move the levels: no references kept)
    Level& f = levels_[nl - 1];
    Level& coarse = levels_[nl];
    coarse_pattern(f.A, f.agg, n2, f.slot, coarse.A, w.pattern);
    galerkin_values(f.A, f.agg, f.slot, coarse.A);
    ++nl;
  }
  levels_.resize(nl);
  levels_.back().agg.clear();
  finish_setup();
}

void AggregationMultigrid::setup_keeping_aggregates(const CsrMatrix& A) {
  if (levels_.size() < 2 || levels_[0].A.n != A.n) {
    setup(A);
    return;
  }
  SetupScratch& w = scratch_;
  constexpr int kHole = -2, kPending = -1;
  const auto uncoupled = [](const CsrMatrix& M, std::vector<char>& flag) {
    flag.assign(std::size_t(M.n), 1);
    for (int i = 0; i < M.n; ++i)
      for (int k = M.row_start[std::size_t(i)]; k < M.row_start[std::size_t(i) + 1]; ++k)
        if (M.val[std::size_t(k)] != 0) {
          flag[std::size_t(i)] = 0;
          break;
        }
  };
  // old_free: per old row of the present level, whether it had no couplings; carry: per row of
  // the present level, its old row (−1: a row the old hierarchy did not have)
  std::vector<char>& old_free = w.old_free;
  std::vector<char>& now_free = w.now_free;
  std::vector<int>& carry = w.carry;
  std::vector<int>& next_carry = w.next_carry;
  std::vector<int>& agg = w.agg1;
  std::vector<int>& remap = w.agg2;
  uncoupled(levels_[0].A, old_free);
  levels_[0].A = A;
  carry.resize(std::size_t(A.n));
  for (int i = 0; i < A.n; ++i) carry[std::size_t(i)] = i;
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    Level& f = levels_[l];
    const CsrMatrix& F = f.A;  // this level's new matrix
    const int n_old_coarse = levels_[l + 1].A.n;
    uncoupled(F, now_free);
    agg.assign(std::size_t(F.n), kPending);
    for (int i = 0; i < F.n; ++i) {
      const int o = carry[std::size_t(i)];
      if (now_free[std::size_t(i)])
        agg[std::size_t(i)] = kHole;
      else if (o >= 0 && !old_free[std::size_t(o)])
        agg[std::size_t(i)] = f.agg[std::size_t(o)];
    }
    // rows that gained couplings join the aggregate of their strongest kept neighbour, or
    // make one of their own
    int fresh = n_old_coarse;
    for (int i = 0; i < F.n; ++i) {
      if (agg[std::size_t(i)] != kPending) continue;
      int best = -1;
      double best_a = 0;
      for (int k = F.row_start[std::size_t(i)]; k < F.row_start[std::size_t(i) + 1]; ++k) {
        const int j = F.col[std::size_t(k)];
        if (agg[std::size_t(j)] < 0 || -F.val[std::size_t(k)] <= best_a) continue;
        best_a = -F.val[std::size_t(k)];
        best = j;
      }
      agg[std::size_t(i)] = best >= 0 ? agg[std::size_t(best)] : fresh++;
    }
    const int hole = fresh++;
    for (int& a : agg)
      if (a == kHole) a = hole;
    // aggregates numbered afresh in their old order, the new ones after; emptied ones dropped
    remap.assign(std::size_t(fresh), -1);
    for (int a : agg) remap[std::size_t(a)] = 0;
    int nc = 0;
    next_carry.clear();
    for (int a = 0; a < fresh; ++a)
      if (remap[std::size_t(a)] == 0) {
        remap[std::size_t(a)] = nc++;
        next_carry.push_back(a < n_old_coarse ? a : -1);
      }
    for (int& a : agg) a = remap[std::size_t(a)];
    std::swap(f.agg, agg);
    Level& c = levels_[l + 1];
    uncoupled(c.A, old_free);  // the old coarse rows, before their matrix is replaced
    coarse_pattern(F, f.agg, nc, f.slot, w.pairs, w.pattern);
    galerkin_values(F, f.agg, f.slot, w.pairs);
    std::swap(c.A, w.pairs);
    std::swap(carry, next_carry);
  }
  levels_.back().agg.clear();
  finish_setup();
}

std::vector<std::vector<int>> AggregationMultigrid::aggregates() const {
  std::vector<std::vector<int>> a;
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) a.push_back(levels_[l].agg);
  return a;
}

void AggregationMultigrid::setup_with_aggregates(const CsrMatrix& A, const std::vector<std::vector<int>>& aggregates) {
  SetupScratch& w = scratch_;
  levels_.resize(aggregates.size() + 1);
  levels_[0].A = A;
  for (std::size_t l = 0; l < aggregates.size(); ++l) {
    Level& f = levels_[l];
    const std::vector<int>& agg = aggregates[l];
    int nc = 0;
    for (int a : agg) nc = std::max(nc, a + 1);
    if (agg.size() != std::size_t(f.A.n) || agg.empty() || *std::min_element(agg.begin(), agg.end()) < 0)
      throw std::invalid_argument("AggregationMultigrid::setup_with_aggregates: level " + std::to_string(l) + " has " +
                                  std::to_string(f.A.n) + " rows and " + std::to_string(agg.size()) + " aggregate indices");
    f.agg = agg;
    coarse_pattern(f.A, f.agg, nc, f.slot, w.pairs, w.pattern);
    galerkin_values(f.A, f.agg, f.slot, w.pairs);
    std::swap(levels_[l + 1].A, w.pairs);
  }
  levels_.back().agg.clear();
  finish_setup();
}

void AggregationMultigrid::finish_setup() {
  SetupScratch& w = scratch_;
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    Level& L = levels_[l];
    const int nc = levels_[l + 1].A.n;
    L.member_start.assign(std::size_t(nc) + 1, 0);
    for (int a : L.agg) ++L.member_start[std::size_t(a) + 1];
    for (int I = 0; I < nc; ++I) L.member_start[std::size_t(I) + 1] += L.member_start[std::size_t(I)];
    L.members.resize(L.agg.size());
    w.pattern.fill.assign(L.member_start.begin(), L.member_start.end() - 1);
    for (std::size_t i = 0; i < L.agg.size(); ++i) L.members[std::size_t(w.pattern.fill[std::size_t(L.agg[i])]++)] = int(i);
  }
  // The finest level's colouring waits for its first cycle without a fine operator of its own
  // (ensure_fine_colouring): an overset hierarchy, set up again as cells change type, smooths
  // the true matrix there with that matrix's colours and never needs it (three quarters of the
  // colouring's work).
  fine_colours_ready_ = false;
  for (std::size_t l = 1; l < levels_.size(); ++l) levels_[l].colours = greedy_colouring(levels_[l].A);
  for (std::size_t l = 1; l + 1 < levels_.size(); ++l) {
    Level& L = levels_[l];
    residual_rows(L.colours, L.member_start, L.members, levels_[l + 1].A.n, L.residual_start, L.residual_members);
  }
  for (auto& L : levels_) {
    L.inv_diag.resize(std::size_t(L.A.n));
    for (int i = 0; i < L.A.n; ++i) L.inv_diag[std::size_t(i)] = 1.0 / L.A.diag[std::size_t(i)];
    // work vectors: every cycle writes them before it reads them
    L.x.resize(std::size_t(L.A.n));
    L.b.resize(std::size_t(L.A.n));
    if (s_.k_cycle)
      for (auto* v : {&L.kb, &L.v1, &L.v2, &L.w1, &L.w2}) v->resize(std::size_t(L.A.n));
  }
  factor_coarsest();
}

void AggregationMultigrid::update_values(const CsrMatrix& A) {
  if (levels_.empty() || A.n != levels_[0].A.n || A.col.size() != levels_[0].A.col.size())
    throw std::logic_error("AggregationMultigrid::update_values: sparsity differs from the set-up matrix");
  levels_[0].A.val = A.val;
  levels_[0].A.diag = A.diag;
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l)
    galerkin_values(levels_[l].A, levels_[l].agg, levels_[l].slot, levels_[l + 1].A);
  for (auto& L : levels_)
    for (int i = 0; i < L.A.n; ++i) L.inv_diag[std::size_t(i)] = 1.0 / L.A.diag[std::size_t(i)];
  factor_coarsest();
}

void AggregationMultigrid::factor_coarsest() {
  const CsrMatrix& C = levels_.back().A;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(C.n, C.n);
  for (int i = 0; i < C.n; ++i) {
    D(i, i) = C.diag[std::size_t(i)];
    for (int k = C.row_start[std::size_t(i)]; k < C.row_start[std::size_t(i) + 1]; ++k)
      D(i, C.col[std::size_t(k)]) = C.val[std::size_t(k)];
  }
  coarse_llt_.compute(D);
  if (coarse_llt_.info() != Eigen::Success)
    throw std::runtime_error("AggregationMultigrid: coarsest matrix is not positive definite (" +
                             std::to_string(C.n) + " unknowns): the pressure matrix needs a fixed value somewhere");
}

void AggregationMultigrid::set_fine_operator(const CsrMatrix* A, const Colouring* colours, bool refresh) {
  fine_override_ = A;
  fine_colours_ = A ? colours : nullptr;
  if (fine_colours_ && refresh) {
    fine_inv_diag_.resize(std::size_t(A->n));
    for (int i = 0; i < A->n; ++i) fine_inv_diag_[std::size_t(i)] = 1.0 / A->diag[std::size_t(i)];
    if (levels_.size() > 1)
      residual_rows(*colours, levels_[0].member_start, levels_[0].members, levels_[1].A.n, fine_residual_start_,
                    fine_residual_members_);
  }
}

void AggregationMultigrid::ensure_fine_colouring() {
  if (fine_colours_ready_ || levels_.size() < 2) return;
  Level& L = levels_[0];
  L.colours = greedy_colouring(L.A);
  residual_rows(L.colours, L.member_start, L.members, levels_[1].A.n, L.residual_start, L.residual_members);
  fine_colours_ready_ = true;
}

std::vector<double> AggregationMultigrid::level_entries_per_row() const {
  std::vector<double> e;
  for (const auto& L : levels_) e.push_back(L.A.n > 0 ? double(L.A.col.size()) / L.A.n : 0.0);
  return e;
}

std::vector<int> AggregationMultigrid::level_sizes() const {
  std::vector<int> s;
  for (const auto& L : levels_) s.push_back(L.A.n);
  return s;
}

void AggregationMultigrid::apply(const double* r, double* z) {
  Level& L0 = levels_[0];
  std::copy(r, r + L0.A.n, L0.b.begin());
  cycle(0);
  std::copy(L0.x.begin(), L0.x.end(), z);
}

void AggregationMultigrid::cycle(std::size_t l) {
  Level& L = levels_[l];
  const CsrMatrix& A = L.A;
  const int n = A.n;
  if (l + 1 == levels_.size()) {
    Eigen::Map<const Eigen::VectorXd> b(L.b.data(), n);
    Eigen::Map<Eigen::VectorXd>(L.x.data(), n) = coarse_llt_.solve(b);
    return;
  }
  std::fill(L.x.begin(), L.x.end(), 0.0);
  const CsrMatrix* Af = l == 0 ? fine_override_ : nullptr;
  if (l == 0 && !Af) ensure_fine_colouring();
  auto lexicographic = [&](bool backward) {
    for (int t = 0; t < n; ++t) {
      const int i = backward ? n - 1 - t : t;
      double r = L.b[std::size_t(i)];
      for (int k = Af->row_start[std::size_t(i)]; k < Af->row_start[std::size_t(i) + 1]; ++k)
        r -= Af->val[std::size_t(k)] * L.x[std::size_t(Af->col[std::size_t(k)])];
      L.x[std::size_t(i)] = r / Af->diag[std::size_t(i)];
    }
  };
  if (Af && fine_colours_)
    coloured_gauss_seidel_sweeps(*Af, *fine_colours_, fine_inv_diag_, L.b.data(), L.x.data(), s_.pre_sweeps, false, true);
  else if (Af)
    for (int s = 0; s < s_.pre_sweeps; ++s) lexicographic(false);
  else
    coloured_gauss_seidel_sweeps(A, L.colours, L.inv_diag, L.b.data(), L.x.data(), s_.pre_sweeps, false, true);
  // restriction of the residual b − A x, summed per aggregate (the true rows after a
  // lexicographic sweep: all of them)
  Level& C = levels_[l + 1];
  const CsrMatrix& Ar = Af ? *Af : A;
  const std::vector<int>& start =
      Af ? (fine_colours_ ? fine_residual_start_ : L.member_start) : L.residual_start;
  const std::vector<int>& members =
      Af ? (fine_colours_ ? fine_residual_members_ : L.members) : L.residual_members;
  parallel_for(0, C.A.n, [&](int I) {
    double s = 0;
    for (int m = start[std::size_t(I)]; m < start[std::size_t(I) + 1]; ++m) {
      const int i = members[std::size_t(m)];
      double r = L.b[std::size_t(i)] - Ar.diag[std::size_t(i)] * L.x[std::size_t(i)];
      for (int k = Ar.row_start[std::size_t(i)]; k < Ar.row_start[std::size_t(i) + 1]; ++k)
        r -= Ar.val[std::size_t(k)] * L.x[std::size_t(Ar.col[std::size_t(k)])];
      s += r;
    }
    C.b[std::size_t(I)] = s;
  });
  const bool krylov = s_.k_cycle && l + 2 < levels_.size();
  if (krylov)
    krylov_coarse_solve(l + 1);
  else
    cycle(l + 1);
  const double alpha = krylov ? 1.0 : s_.correction_scale;
  parallel_for(0, n, [&](int i) { L.x[std::size_t(i)] += alpha * C.x[std::size_t(L.agg[std::size_t(i)])]; });
  if (Af && fine_colours_)
    coloured_gauss_seidel_sweeps(*Af, *fine_colours_, fine_inv_diag_, L.b.data(), L.x.data(), s_.post_sweeps, true);
  else if (Af)
    for (int s = 0; s < s_.post_sweeps; ++s) lexicographic(true);
  else
    coloured_gauss_seidel_sweeps(A, L.colours, L.inv_diag, L.b.data(), L.x.data(), s_.post_sweeps, true);
}

}  // namespace panto::hifi

namespace panto::hifi {

// Two steps of flexible conjugate gradients on level l's A x = b, each preconditioned by a
// cycle of level l (Notay 2010, Algorithm 3.2): the K-cycle, whose convergence does not decay
// with the number of levels as the V-cycle's does for piecewise-constant prolongation.
void AggregationMultigrid::krylov_coarse_solve(std::size_t l) {
  Level& L = levels_[l];
  const CsrMatrix& A = L.A;
  const auto n = std::size_t(A.n);
  auto dot = [n](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
  };
  L.kb = L.b;  // the cycle overwrites b and x
  cycle(l);
  L.v1 = L.x;
  A.multiply(L.v1.data(), L.w1.data());
  const double rho1 = dot(L.v1, L.w1), alpha1 = dot(L.v1, L.kb);
  const double c1 = alpha1 / rho1;
  // r2 = b − c1 w1
  double r0 = 0, r2n = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r0 += L.kb[i] * L.kb[i];
    L.b[i] = L.kb[i] - c1 * L.w1[i];
    r2n += L.b[i] * L.b[i];
  }
  if (r2n <= 0.0625 * r0) {
    for (std::size_t i = 0; i < n; ++i) L.x[i] = c1 * L.v1[i];
    return;
  }
  L.kb = L.b;
  cycle(l);
  L.v2 = L.x;
  A.multiply(L.v2.data(), L.w2.data());
  const double gamma = dot(L.v1, L.w2), beta = dot(L.v2, L.w2), alpha2 = dot(L.v2, L.kb);
  const double rho2 = beta - gamma * gamma / rho1;
  const double a1 = c1 - gamma * alpha2 / (rho1 * rho2), a2 = alpha2 / rho2;
  for (std::size_t i = 0; i < n; ++i) L.x[i] = a1 * L.v1[i] + a2 * L.v2[i];
}

}  // namespace panto::hifi
