#include "hifi/linalg/pressure_solver.h"

#include "core/error.h"
#include "hifi/linalg/multigrid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace panto::hifi {

void FaceMatrix::multiply(const Mesh& m, const std::vector<double>& x, std::vector<double>& y) const {
  y.resize(x.size());
  for (int c = 0; c < m.n_cells; ++c) y[std::size_t(c)] = diag[std::size_t(c)] * x[std::size_t(c)];
  for (int f = 0; f < m.n_faces(); ++f) {
    const auto P = std::size_t(m.owner[std::size_t(f)]), N = std::size_t(m.neighbour[std::size_t(f)]);
    y[P] += off[std::size_t(f)] * x[N];
    y[N] += off[std::size_t(f)] * x[P];
  }
}

namespace {
struct FgmresWork {
  Eigen::MatrixXd V, Z;          // the Krylov basis and its preconditioned images, one column each
  std::vector<double> w;
  std::vector<double> partial;   // per-chunk sums of the fused Gram–Schmidt passes
};

MultigridSettings multigrid_settings(const PressureSolverSettings& s) {
  MultigridSettings m;
  m.k_cycle = s.k_cycle;
  m.compact_aggregates = s.compact_aggregates;
  m.dominant_matching = s.dominant_matching;
  return m;
}

}  // namespace

struct PressureSolver::Impl {
  const Mesh& mesh;
  PressureSolverSettings s;
  // own multigrid: the off-diagonal pattern, the face of each entry, the Krylov vectors
  RowPattern pattern;
  CsrMatrix csr;
  std::vector<double> csr_source_off;  // the face values csr was gathered from
  bool csr_current = false;            // csr and mg hold the values of csr_source_off
  AggregationMultigrid mg;
  AggregationMultigrid mg_overset;  // hierarchy of the overset stand-in, rebuilt per assembly
  FgmresWork fgmres;
  std::vector<double> bordered_rhs;
  std::vector<double> r, z, p, q, r_old;

  Impl(const Mesh& m, PressureSolverSettings st)
      : mesh(m), s(st), mg(multigrid_settings(st)), mg_overset(multigrid_settings(st)) {
    const int n = m.n_cells;
    pattern = RowPattern::of(m);
    csr = pattern.matrix();
    {
      // Aggregates from the geometric Laplacian (face coefficients |S|²/(S·d), a small shift
      // making it definite), not from the first pressure matrix: the hierarchy then depends
      // on the mesh alone, and a restarted run continues with the very same preconditioner.
      std::vector<double> off(std::size_t(m.n_faces()));
      for (int f = 0; f < m.n_faces(); ++f)
        off[std::size_t(f)] = -m.Sf[std::size_t(f)].squaredNorm() / m.Sf[std::size_t(f)].dot(m.d[std::size_t(f)]);
      pattern.gather(off, off, csr);
      for (int c = 0; c < n; ++c) {
        double s = 0;
        for (int k = csr.row_start[std::size_t(c)]; k < csr.row_start[std::size_t(c) + 1]; ++k) s -= csr.val[std::size_t(k)];
        csr.diag[std::size_t(c)] = 1.001 * s;
      }
      mg.setup(csr);
    }
    for (auto* v : {&r, &z, &p, &q}) v->assign(std::size_t(n), 0.0);
  }
};

PressureSolver::PressureSolver(const Mesh& mesh, PressureSolverSettings settings)
    : impl_(std::make_unique<Impl>(mesh, settings)) {}

PressureSolver::~PressureSolver() = default;

namespace {
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return deterministic_dot(a.data(), b.data(), int(a.size()));
}
}  // namespace

namespace {

// Σ a_q b_q over [lo, hi) with four running sums (a fixed order: deterministic), which the
// single sum's add latency would otherwise bound.
inline double chunk_dot(const double* a, const double* b, int lo, int hi) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int q = lo;
  for (; q + 4 <= hi; q += 4) {
    s0 += a[q] * b[q];
    s1 += a[q + 1] * b[q + 1];
    s2 += a[q + 2] * b[q + 2];
    s3 += a[q + 3] * b[q + 3];
  }
  for (; q < hi; ++q) s0 += a[q] * b[q];
  return (s0 + s1) + (s2 + s3);
}

// w ← w − Σ_{i<k} h_i v_i with h_i = w·v_i (classical Gram–Schmidt), the h_i into h[0..k);
// returns the new ‖w‖². Two passes over the rows, chunk by chunk: the first forms
// every h_i while a chunk of w stays in cache, the second subtracts them and forms the new
// ‖w‖². Each pass is one block product of the chunk's rows of the basis (Eigen's vectorised
// matrix–vector kernels: w is read once per chunk, not once per basis vector). The per-chunk
// sums are added in chunk order, so the result does not depend on the thread count (as
// deterministic_dot).
double project_out(const Eigen::MatrixXd& V, int k, std::vector<double>& w, double* h, std::vector<double>& partial) {
  const int n = int(w.size());
  const int nc = (n + kRowChunk - 1) / kRowChunk;
  const auto stride = std::size_t(k);
  partial.assign(std::size_t(nc) * stride, 0.0);
  parallel_for(0, nc, [&](int c) {
    const int lo = c * kRowChunk, len = std::min(n, lo + kRowChunk) - lo;
    Eigen::Map<Eigen::VectorXd>(partial.data() + std::size_t(c) * stride, k).noalias() =
        V.block(lo, 0, len, k).transpose() * Eigen::Map<const Eigen::VectorXd>(w.data() + lo, len);
  }, 1);
  Eigen::Map<Eigen::VectorXd> hv(h, k);
  hv.setZero();
  for (int c = 0; c < nc; ++c) hv += Eigen::Map<const Eigen::VectorXd>(partial.data() + std::size_t(c) * stride, k);
  parallel_for(0, nc, [&](int c) {
    const int lo = c * kRowChunk, len = std::min(n, lo + kRowChunk) - lo;
    Eigen::Map<Eigen::VectorXd> wc(w.data() + lo, len);
    wc.noalias() -= V.block(lo, 0, len, k) * hv;
    partial[std::size_t(c)] = chunk_dot(w.data(), w.data(), lo, lo + len);
  }, 1);
  double after = 0;
  for (int c = 0; c < nc; ++c) after += partial[std::size_t(c)];
  return after;
}

// Restarted flexible GMRES, right-preconditioned (Saad 1993, "A flexible inner-outer
// preconditioned GMRES algorithm", SIAM J. Sci. Comput. 14): one multigrid cycle and one
// product per iteration, and the preconditioner may change from one iteration to the next
// (the K-cycle's coarse Krylov steps make it nonlinear). Classical Gram–Schmidt in two fused
// passes, without reorthogonalisation (PETSc's default for GMRES, KSP_GMRES_CGS_REFINE_NEVER):
// 10 % less time per overset step than modified Gram–Schmidt, the same iterations. The DGKS
// test for a second pass (‖w‖ below 1/√2 of its value) fired in 88 % of the iterations, as
// it must where a strong preconditioner leaves A z_j mostly inside the basis, and took all of
// that back. A restart forms the true residual, so a basis that lost orthogonality costs
// iterations, not accuracy. Givens rotations; the residual norm is monotone. Ends at ‖b − A x‖ ≤ tol ‖b‖ or max_iterations.
template <class Op, class Prec>
void fgmres(const Op& A, const Prec& M, const std::vector<double>& b, std::vector<double>& x,
            double tol, double bnorm, int max_iterations, FgmresWork& work, LinearSolveReport& rep) {
  constexpr int kRestart = 30;
  const auto n = b.size();
  auto& V = work.V;
  auto& Z = work.Z;
  auto& w = work.w;
  // kept between solves, the rows of the longest system so far (the bordered final corrector
  // has a few more than the others): no allocation per solve; each column's first n rows hold
  // the vector
  if (V.rows() < Eigen::Index(n)) {
    V.resize(Eigen::Index(n), kRestart + 1);
    Z.resize(Eigen::Index(n), kRestart);
  }
  w.resize(n);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(kRestart + 1, kRestart);
  Eigen::VectorXd g(kRestart + 1), cs(kRestart), sn(kRestart);
  int it = 0;
  double rnorm = 0;
  bool first = true;
  for (;;) {
    A(x.data(), w.data());
    double* v0 = V.col(0).data();
    parallel_for(std::size_t(0), n, [&](std::size_t i) { v0[i] = b[i] - w[i]; });
    rnorm = std::sqrt(deterministic_dot(v0, v0, int(n)));
    if (first) rep.initial_residual = rnorm / bnorm;
    first = false;
    if (!(rnorm > tol * bnorm) || it >= max_iterations) break;
    const double inv = 1.0 / rnorm;
    parallel_for(std::size_t(0), n, [&](std::size_t i) { v0[i] *= inv; });
    g.setZero();
    g(0) = rnorm;
    int j = 0;
    for (; j < kRestart && it < max_iterations; ++j, ++it) {
      M(V.col(j).data(), Z.col(j).data());
      A(Z.col(j).data(), w.data());
      const double after = project_out(V, j + 1, w, &H(0, j), work.partial);  // H is column-major
      const double hn = std::sqrt(after);
      H(j + 1, j) = hn;
      if (hn > 0) {
        double* vn = V.col(j + 1).data();
        const double inv_hn = 1.0 / hn;
        parallel_for(std::size_t(0), n, [&](std::size_t q) { vn[q] = w[q] * inv_hn; });
      }
      for (int i = 0; i < j; ++i) {
        const double t = cs(i) * H(i, j) + sn(i) * H(i + 1, j);
        H(i + 1, j) = -sn(i) * H(i, j) + cs(i) * H(i + 1, j);
        H(i, j) = t;
      }
      const double d = std::hypot(H(j, j), H(j + 1, j));
      cs(j) = d > 0 ? H(j, j) / d : 1.0;
      sn(j) = d > 0 ? H(j + 1, j) / d : 0.0;
      H(j, j) = d;
      H(j + 1, j) = 0;
      g(j + 1) = -sn(j) * g(j);
      g(j) = cs(j) * g(j);
      if (std::abs(g(j + 1)) <= tol * bnorm || hn == 0) {
        ++j;
        ++it;
        break;
      }
    }
    // x += Z y with H y = g on the j columns built, chunk by chunk (one block product each)
    const Eigen::VectorXd y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    const int nrows = int(n), nc = (nrows + kRowChunk - 1) / kRowChunk;
    parallel_for(0, nc, [&](int c) {
      const int lo = c * kRowChunk, len = std::min(nrows, lo + kRowChunk) - lo;
      Eigen::Map<Eigen::VectorXd>(x.data() + lo, len).noalias() += Z.block(lo, 0, len, j) * y;
    }, 1);
  }
  rep.iterations = it;
  rep.final_residual = rnorm / bnorm;
  rep.converged = std::isfinite(rnorm) && rnorm <= tol * bnorm * 1.0001;
}

}  // namespace

// The start both multigrid solves share: the tolerance, ‖b‖ (x = 0 and nothing to do when
// b = 0: returns false) and the coarse matrices of P.
bool PressureSolver::begin_multigrid_solve(const FaceMatrix& P, const std::vector<double>& b, std::vector<double>& x,
                                           double rel_tol, LinearSolveReport& rep, double& tol, double& bnorm) {
  Impl& im = *impl_;
  tol = rel_tol > 0 ? rel_tol : im.s.tolerance;
  bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    rep.converged = true;
    return false;
  }
  // a later PISO corrector of a step solves with the same matrix (rAU is the momentum
  // solve's): the coarse levels are kept (values compared, so this is exact)
  if (im.csr_current && P.diag == im.csr.diag && P.off == im.csr_source_off) return true;
  im.csr.diag = P.diag;
  im.pattern.gather(P.off, P.off, im.csr);
  im.mg.update_values(im.csr);
  im.csr_source_off = P.off;
  im.csr_current = true;
  return true;
}

LinearSolveReport PressureSolver::solve(const FaceMatrix& A, const std::vector<double>& b,
                                        std::vector<double>& x, double rel_tol) {
  Impl& im = *impl_;
  const int n = im.mesh.n_cells;
  LinearSolveReport rep;
  double tol = 0, bnorm = 0;
  const auto ts = std::chrono::steady_clock::now();
  if (!begin_multigrid_solve(A, b, x, rel_tol, rep, tol, bnorm)) return rep;
  const auto te = std::chrono::steady_clock::now();
  // preconditioned conjugate gradients, relative 2-norm residual
  im.csr.multiply(x.data(), im.q.data());
  parallel_for(0, n, [&](int i) { im.r[std::size_t(i)] = b[std::size_t(i)] - im.q[std::size_t(i)]; });
  double rnorm = std::sqrt(dot(im.r, im.r));
  rep.initial_residual = rnorm / bnorm;
  int it = 0;
  double rz = 0;
  while (rnorm > tol * bnorm && it < im.s.max_iterations) {
    im.mg.apply(im.r.data(), im.z.data());
    double rz_new = dot(im.r, im.z);
    // flexible CG (Polak–Ribière β) for a nonlinear preconditioner
    const double rz_beta = im.mg.nonlinear() && it > 0 ? rz_new - dot(im.r_old, im.z) : rz_new;
    if (im.mg.nonlinear()) im.r_old = im.r;
    if (it == 0)
      im.p = im.z;
    else {
      const double beta = rz_beta / rz;
      parallel_for(0, n, [&](int i) { im.p[std::size_t(i)] = im.z[std::size_t(i)] + beta * im.p[std::size_t(i)]; });
    }
    rz = rz_new;
    im.csr.multiply(im.p.data(), im.q.data());
    const double alpha = rz / dot(im.p, im.q);
    parallel_for(0, n, [&](int i) {
      x[std::size_t(i)] += alpha * im.p[std::size_t(i)];
      im.r[std::size_t(i)] -= alpha * im.q[std::size_t(i)];
    });
    rnorm = std::sqrt(dot(im.r, im.r));
    ++it;
  }
  rep.iterations = it;
  rep.final_residual = rnorm / bnorm;
  rep.converged = std::isfinite(rnorm) && rnorm <= tol * bnorm * 1.0001;
  rep.setup_s = std::chrono::duration<double>(te - ts).count();
  rep.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
  return rep;
}

void PressureSolver::set_overset_operator(const CsrMatrix& coarse_pattern, bool keep_aggregates) {
  if (keep_aggregates)
    impl_->mg_overset.setup_keeping_aggregates(coarse_pattern);
  else
    impl_->mg_overset.setup(coarse_pattern);
}

std::vector<std::vector<int>> PressureSolver::overset_aggregates() const { return impl_->mg_overset.aggregates(); }

void PressureSolver::set_overset_operator(const CsrMatrix& coarse_pattern, const std::vector<std::vector<int>>& aggregates) {
  impl_->mg_overset.setup_with_aggregates(coarse_pattern, aggregates);
}

LinearSolveReport PressureSolver::solve_nonsymmetric(const CsrMatrix& A, const CsrMatrix* coarse_source,
                                                     const std::vector<double>& b, std::vector<double>& x,
                                                     double rel_tol, const Border* border,
                                                     const Colouring* colours) {
  Impl& im = *impl_;
  PANTO_CHECK(im.mg_overset.ready(), "the overset pressure solve needs set_overset_operator first");
  const std::size_t n = b.size();
  const std::size_t m = border ? border->rhs.size() : 0;
  PANTO_CHECK(x.size() == n + m && (!border || (border->column.size() == m && border->row.size() == m &&
                                                 border->scale.size() == m)),
              "bordered overset solve: one column, row, right-hand side and scale per extra unknown");
  LinearSolveReport rep;
  const auto ts = std::chrono::steady_clock::now();
  const double tol = rel_tol > 0 ? rel_tol : im.s.tolerance;
  std::vector<double>& bb = im.bordered_rhs;
  bb.assign(b.begin(), b.end());
  if (border) bb.insert(bb.end(), border->rhs.begin(), border->rhs.end());
  const double bnorm = std::sqrt(dot(bb, bb));
  if (bnorm == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    rep.converged = true;
    return rep;
  }
  AggregationMultigrid& mg = im.mg_overset;
  if (coarse_source) mg.update_values(*coarse_source);
  mg.set_fine_operator(&A, colours, /*refresh=*/coarse_source != nullptr);
  const auto op = [&](const double* in, double* out) {
    A.multiply(in, out);
    for (std::size_t k = 0; k < m; ++k) {
      for (const auto& [i, v] : border->column[k]) out[i] += v * in[n + k];
      double s = 0;
      for (const auto& [i, v] : border->row[k]) s += v * in[i];
      out[n + k] = s;
    }
  };
  const auto prec = [&](const double* in, double* out) {
    mg.apply(in, out);
    for (std::size_t k = 0; k < m; ++k) out[n + k] = in[n + k] / border->scale[k];
  };
  const auto te = std::chrono::steady_clock::now();
  fgmres(op, prec, bb, x, tol, bnorm, im.s.max_iterations, im.fgmres, rep);
  mg.set_fine_operator(nullptr);
  rep.setup_s = std::chrono::duration<double>(te - ts).count();
  rep.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
  return rep;
}

}  // namespace panto::hifi
