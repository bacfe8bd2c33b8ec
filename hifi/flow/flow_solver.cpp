#include "hifi/flow/flow_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include "core/error.h"
#include "core/binary_io.h"

namespace panto::hifi {


using Vec = Eigen::Vector2d;

struct FlowSolver::BoundaryFace {
  int cell;
  Vec Sf, Cf;
  double d;  // centroid-to-face distance along the normal, m
  FlowBoundary::Kind kind;
  Vec U_bc;  // as configured
  Vec U;     // in effect: a wall moves with its grid
  double p;
};

FlowSolver::FlowSolver(const Mesh& mesh, FlowSettings settings,
                       std::map<std::string, FlowBoundary> boundaries)
    : mesh_(mesh), s_(settings), bc_(std::move(boundaries)) {
  for (const auto& patch : mesh_.patches)
    if (!bc_.count(patch.name))
      throw std::invalid_argument("boundary patch '" + patch.name +
                                  "' has no boundary condition: expected an entry for it");
  build_boundary_faces();
  const auto n = std::size_t(mesh_.n_cells);
  u_.assign(n, 0.0);
  v_ = p_ = u0_ = v0_ = u00_ = v00_ = u_;
  phi_.assign(std::size_t(mesh_.n_faces()), 0.0);
  phi0_ = phi00_ = phi_;
  bphi_.assign(bfaces_.size(), 0.0);
  bphi0_ = bphi00_ = bphi_;
  grad_U_.assign(n, Eigen::Matrix2d::Zero());
  cell_faces_ = cell_face_adjacency(mesh_);
  rows_ = RowPattern::of(mesh_);
  M_ = rows_.matrix();
  psolver_ = std::make_unique<PressureSolver>(mesh_, s_.pressure);
}

FlowSolver::~FlowSolver() = default;

// Face loops run in two parallel passes: one over faces writing per-face values, one over
// cells summing their faces (+ as owner, − as neighbour) in row order. No two threads write
// one cell, and the order of every sum is fixed: results do not depend on the thread count.
void FlowSolver::set_overset(const OversetAssembly* a) {
  const auto n = std::size_t(mesh_.n_cells);
  overset_ = a;
  receptor_of_.assign(n, -1);
  if (!a) {
    prev_type_.clear();
    return;
  }
  PANTO_CHECK(a->type.size() == n, "overset assembly of another mesh");
  for (std::size_t k = 0; k < a->receptor.size(); ++k) receptor_of_[std::size_t(a->receptor[k])] = int(k);
  overset_pressure_.begin_assembly(mesh_, *a);
  // Holes hold zero. Their rows are identity rows x_h = b_h of the momentum and pressure
  // systems, so a value kept there counts in the norm of the right-hand side that the
  // solvers' relative tolerances refer to: the frozen pressures of the holes outweighed the
  // divergence of the field cells, and a non-final PISO corrector stopped after one Krylov
  // iteration. On a moving grid the unconverged pressure came back as a step-to-step (2Δt)
  // oscillation of the wall pressure (docs/overset.md). Hole velocities also drifted, being
  // extrapolated 2uⁿ − uⁿ⁻¹ every step.
  for (std::size_t c = 0; c < n; ++c)
    if (a->type[c] == CellType::hole) u_[c] = v_[c] = p_[c] = u0_[c] = v0_[c] = u00_[c] = v00_[c] = 0;
  std::vector<int> outlet_cells;
  for (const auto& b : bfaces_)
    if (b.kind == FlowBoundary::Kind::kPressureOutlet) outlet_cells.push_back(b.cell);
  fringe_mass_.set_assembly(mesh_, *a, s_.fringe_mass_correction, outlet_cells);
  changed_type_ = 0;
  if (!prev_type_.empty())
    for (std::size_t c = 0; c < n; ++c) changed_type_ += a->type[c] != prev_type_[c];
  overset_pressure_.follow_assembly(*a, int(n), changed_type_ == 0 && prev_type_.size() == n, *psolver_);
  if (!prev_type_.empty()) {
    // Cells solved again after being holes or receptors: their history is the present value
    // (the BDF2 step becomes locally Euler-like once), and so is that of their faces.
    std::vector<char> emerging(n, 0);
    for (std::size_t c = 0; c < n; ++c)
      if (a->type[c] == CellType::field && prev_type_[c] != CellType::field) {
        emerging[c] = 1;
        u0_[c] = u_[c];
        v0_[c] = v_[c];
      }
    for (std::size_t f = 0; f < phi_.size(); ++f)
      if (emerging[std::size_t(mesh_.owner[f])] || emerging[std::size_t(mesh_.neighbour[f])]) phi0_[f] = phi_[f];
    // Holes turned receptors held zero: their pressure from their donors, the pressure
    // solve's starting value (zero there made its initial residual 2–3 ‖b‖ in such steps).
    for (std::size_t k = 0; k < a->receptor.size(); ++k) {
      const auto r = std::size_t(a->receptor[k]);
      if (prev_type_[r] != CellType::hole) continue;
      double q = 0;
      for (int st = a->stencil_offset[k]; st < a->stencil_offset[k + 1]; ++st)
        q += a->stencil_weight[std::size_t(st)] * p_[std::size_t(a->stencil_cell[std::size_t(st)])];
      p_[r] = q;
    }
  }
  prev_type_ = a->type;
}

void FlowSolver::set_grid_velocity(std::vector<Vec> Ug) {
  grid_velocity_ = std::move(Ug);
  const auto nf = std::size_t(mesh_.n_faces());
  if (grid_velocity_.empty()) {
    mesh_phi_.clear();
    bmesh_phi_.clear();
    for (auto& b : bfaces_) b.U = b.U_bc;
    return;
  }
  PANTO_CHECK(grid_velocity_.size() == std::size_t(mesh_.n_cells), "one grid velocity per cell");
  mesh_phi_.resize(nf);
  for (std::size_t f = 0; f < nf; ++f)
    mesh_phi_[f] = grid_velocity_[std::size_t(mesh_.owner[f])].dot(mesh_.Sf[f]);  // owner and neighbour share a grid
  bmesh_phi_.resize(bfaces_.size());
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    auto& b = bfaces_[k];
    const Vec& ug = grid_velocity_[std::size_t(b.cell)];
    bmesh_phi_[k] = ug.dot(b.Sf);
    b.U = b.kind == FlowBoundary::Kind::kWall ? Vec(b.U_bc + ug) : b.U_bc;
  }
}

void FlowSolver::apply_overset_to_velocity() {
  if (!overset_) return;
  overset_->interpolate(u_);
  overset_->interpolate(v_);
}

template <class T>
void FlowSolver::sum_faces(const std::vector<T>& q_face, std::vector<T>& out) const {
  const int n = mesh_.n_cells;
  out.resize(std::size_t(n));
  parallel_for(0, n, [&](int c) {
    T s;
    if constexpr (std::is_arithmetic_v<T>)
      s = 0;
    else
      s = T::Zero();
    for (int k = rows_.row_start[std::size_t(c)]; k < rows_.row_start[std::size_t(c) + 1]; ++k) {
      const T& q = q_face[std::size_t(rows_.face[std::size_t(k)])];
      if (rows_.owner_side[std::size_t(k)])
        s += q;
      else
        s -= q;
    }
    out[std::size_t(c)] = s;
  });
}

void FlowSolver::build_boundary_faces() {
  for (const auto& patch : mesh_.patches) {
    const FlowBoundary& b = bc_.at(patch.name);
    for (std::size_t k = 0; k < patch.size(); ++k) {
      BoundaryFace f;
      f.cell = patch.cell[k];
      f.Sf = patch.Sf[k];
      f.Cf = patch.Cf[k];
      const Vec n = f.Sf.normalized();
      f.d = std::max(1e-300, (f.Cf - mesh_.C[std::size_t(f.cell)]).dot(n));
      f.kind = b.kind;
      f.U_bc = f.U = b.U_mps;
      f.p = b.p_m2ps2;
      if (b.kind == FlowBoundary::Kind::kFarfield)
        f.kind = b.U_mps.dot(f.Sf) < 0 ? FlowBoundary::Kind::kVelocityInlet : FlowBoundary::Kind::kPressureOutlet;
      bfaces_.push_back(f);
    }
  }
}

Vec FlowSolver::boundary_velocity(const BoundaryFace& b, const Vec& uP) const {
  switch (b.kind) {
    case FlowBoundary::Kind::kVelocityInlet:
    case FlowBoundary::Kind::kWall: return b.U;
    case FlowBoundary::Kind::kSlipWall: {
      const Vec n = b.Sf.normalized();
      return uP - uP.dot(n) * n;
    }
    default: return uP;
  }
}

double FlowSolver::boundary_pressure(const BoundaryFace& b) const {
  return b.kind == FlowBoundary::Kind::kPressureOutlet ? b.p : p_[std::size_t(b.cell)];
}

void FlowSolver::initialise(const std::function<Vec(const Vec&)>& U,
                            const std::function<double(const Vec&)>& p) {
  for (int c = 0; c < mesh_.n_cells; ++c) {
    const Vec uc = U(mesh_.C[std::size_t(c)]);
    u_[std::size_t(c)] = uc.x();
    v_[std::size_t(c)] = uc.y();
    p_[std::size_t(c)] = p(mesh_.C[std::size_t(c)]);
  }
  for (int f = 0; f < mesh_.n_faces(); ++f) phi_[std::size_t(f)] = U(mesh_.Cf[std::size_t(f)]).dot(mesh_.Sf[std::size_t(f)]);
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    const auto& b = bfaces_[k];
    bphi_[k] = b.kind == FlowBoundary::Kind::kWall || b.kind == FlowBoundary::Kind::kSlipWall
                   ? 0.0
                   : boundary_velocity(b, U(b.Cf)).dot(b.Sf);
  }
  u0_ = u00_ = u_;
  v0_ = v00_ = v_;
  phi0_ = phi00_ = phi_;
  bphi0_ = bphi00_ = bphi_;
  t_ = 0;
  steps_ = 0;
  update_gradients();
  pressure_gradient(grad_p_);
}

void FlowSolver::update_gradients() {
  // Gauss linear: ∇u_P = (1/V) Σ_f u_f S_f.
  const auto n = std::size_t(mesh_.n_cells);
  const int nf = mesh_.n_faces();
  fu_.resize(std::size_t(nf));
  fv_.resize(std::size_t(nf));
  parallel_for(0, nf, [&](int f) {
    const auto P = std::size_t(mesh_.owner[std::size_t(f)]), N = std::size_t(mesh_.neighbour[std::size_t(f)]);
    const double w = mesh_.w[std::size_t(f)];
    const Vec& S = mesh_.Sf[std::size_t(f)];
    fu_[std::size_t(f)] = (w * u_[P] + (1 - w) * u_[N]) * S;
    fv_[std::size_t(f)] = (w * v_[P] + (1 - w) * v_[N]) * S;
  });
  sum_faces(fu_, gu_);
  sum_faces(fv_, gv_);
  for (const auto& b : bfaces_) {
    const auto P = std::size_t(b.cell);
    const Vec ub = boundary_velocity(b, Vec(u_[P], v_[P]));
    gu_[P] += ub.x() * b.Sf;
    gv_[P] += ub.y() * b.Sf;
  }
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    grad_U_[c].row(0) = (gu_[c] / mesh_.V[c]).transpose();
    grad_U_[c].row(1) = (gv_[c] / mesh_.V[c]).transpose();
  });
}

void FlowSolver::pressure_gradient(std::vector<Vec>& g) {
  const auto n = std::size_t(mesh_.n_cells);
  const int nf = mesh_.n_faces();
  fu_.resize(std::size_t(nf));
  parallel_for(0, nf, [&](int f) {
    const auto P = std::size_t(mesh_.owner[std::size_t(f)]), N = std::size_t(mesh_.neighbour[std::size_t(f)]);
    const double w = mesh_.w[std::size_t(f)];
    fu_[std::size_t(f)] = (w * p_[P] + (1 - w) * p_[N]) * mesh_.Sf[std::size_t(f)];
  });
  sum_faces(fu_, g);
  for (const auto& b : bfaces_) g[std::size_t(b.cell)] += boundary_pressure(b) * b.Sf;
  parallel_for(std::size_t(0), n, [&](std::size_t c) { g[c] /= mesh_.V[c]; });
}

void FlowSolver::assemble_momentum(const std::vector<double>& phi_conv) {
  const auto n = std::size_t(mesh_.n_cells);
  const double dt = s_.dt_s;
  const bool bdf2 = steps_ > 0;
  aP_.assign(n, 0.0);
  aN_owner_.resize(std::size_t(mesh_.n_faces()));
  aN_neigh_.resize(std::size_t(mesh_.n_faces()));
  bu_.assign(n, 0.0);
  bv_.assign(n, 0.0);
  auto nu_at = [&](std::size_t c) { return s_.nu_m2ps + (nu_t_.empty() ? 0.0 : nu_t_[c]); };

  // time derivative: BDF2 (3uⁿ⁺¹ − 4uⁿ + uⁿ⁻¹)/(2Δt), Euler on the first step
  for (std::size_t c = 0; c < n; ++c) {
    const double V = mesh_.V[c];
    if (bdf2) {
      aP_[c] += 1.5 * V / dt;
      bu_[c] += V / dt * (2 * u0_[c] - 0.5 * u00_[c]);
      bv_[c] += V / dt * (2 * v0_[c] - 0.5 * v00_[c]);
    } else {
      aP_[c] += V / dt;
      bu_[c] += V / dt * u0_[c];
      bv_[c] += V / dt * v0_[c];
    }
  }
  // Per face: the off-diagonals seen from both rows and the explicit fluxes q (added to the
  // owner's source, taken from the neighbour's); a row's diagonal gains −(its off-diagonal
  // seen from the other row): the upwind and diffusion parts are conservative.
  const int nf = mesh_.n_faces();
  fu_.resize(std::size_t(nf));
  parallel_for(0, nf, [&](int f) {
    const auto fi = std::size_t(f);
    const auto P = std::size_t(mesh_.owner[fi]), N = std::size_t(mesh_.neighbour[fi]);
    const Vec& S = mesh_.Sf[fi];
    const Vec& d = mesh_.d[fi];
    const double F = phi_conv[fi];
    const double w = mesh_.w[fi];
    const double nuf = w * nu_at(P) + (1 - w) * nu_at(N);
    const double sd = S.dot(d);
    const double D = nuf * S.squaredNorm() / sd;
    // implicit upwind convection and over-relaxed orthogonal diffusion
    aN_owner_[fi] = -std::max(-F, 0.0) - D;
    aN_neigh_[fi] = -std::max(F, 0.0) - D;
    Vec q = Vec::Zero();
    // deferred correction to the higher-order face value
    if (s_.convection != ConvectionScheme::kUpwind) {
      const std::size_t U = F >= 0 ? P : N;
      const double uU = u_[U], vU = v_[U];
      double uf, vf;
      if (s_.convection == ConvectionScheme::kCentral) {
        uf = w * u_[P] + (1 - w) * u_[N];
        vf = w * v_[P] + (1 - w) * v_[N];
      } else {
        // linear upwind: u_f = u_U + ∇u_U · (x_f − x_U), x_U made periodic-consistent via d
        const Vec r = F >= 0 ? Vec(mesh_.Cf[fi] - mesh_.C[P]) : Vec(mesh_.Cf[fi] - (mesh_.C[P] + d));
        uf = uU + grad_U_[U].row(0).dot(r);
        vf = vU + grad_U_[U].row(1).dot(r);
      }
      q -= F * Vec(uf - uU, vf - vU);
    }
    // The transposed half of the stress, ∇·(ν_eff (∇u)ᵀ), explicit: the viscous term is the
    // divergence of 2 ν_eff S, not of ν_eff ∇u. The two differ where ν_t varies (shear layers,
    // the edge of a boundary layer); test FlowSolver.ViscousTermIsTheDivergenceOfTheFullStress.
    // OpenFOAM's dev2 also subtracts ⅔ ν_eff (∇·u) I. We do not: ∇·u = 0, and the trace of the
    // cell-centred gradient is not the face-flux divergence that continuity holds to zero. On
    // a heaving overset grid that trace carried a step-to-step noise that doubled the drag's
    // jumps (studies/viv_cylinder_chang/README.md).
    const Eigen::Matrix2d Gf = w * grad_U_[P] + (1 - w) * grad_U_[N];
    q += nuf * (Gf.transpose() * S);
    // non-orthogonal diffusion, explicit
    const Vec k = S - d * (S.squaredNorm() / sd);
    if (k.squaredNorm() > 1e-24 * S.squaredNorm()) {
      const Vec gu = w * Vec(grad_U_[P].row(0).transpose()) + (1 - w) * Vec(grad_U_[N].row(0).transpose());
      const Vec gv = w * Vec(grad_U_[P].row(1).transpose()) + (1 - w) * Vec(grad_U_[N].row(1).transpose());
      q += nuf * Vec(gu.dot(k), gv.dot(k));
    }
    fu_[fi] = q;
  });
  sum_faces(fu_, gu_);
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    double a = 0;
    for (int k = rows_.row_start[c]; k < rows_.row_start[c + 1]; ++k) {
      const auto f = std::size_t(rows_.face[std::size_t(k)]);
      a -= rows_.owner_side[std::size_t(k)] ? aN_neigh_[f] : aN_owner_[f];
    }
    aP_[c] += a;
    bu_[c] += gu_[c].x();
    bv_[c] += gu_[c].y();
  });
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    const auto& b = bfaces_[k];
    const auto P = std::size_t(b.cell);
    const double F = bphi_[k];
    const double D = nu_at(P) * b.Sf.norm() / b.d;
    switch (b.kind) {
      case FlowBoundary::Kind::kVelocityInlet:
      case FlowBoundary::Kind::kWall:
        bu_[P] -= F * b.U.x();
        bv_[P] -= F * b.U.y();
        aP_[P] += D;
        bu_[P] += D * b.U.x();
        bv_[P] += D * b.U.y();
        break;
      case FlowBoundary::Kind::kPressureOutlet:
        if (F >= 0) {
          aP_[P] += F;  // outflow carries u_P
        } else {
          bu_[P] -= F * u_[P];  // backflow: explicit, keeps the diagonal
          bv_[P] -= F * v_[P];
        }
        break;
      case FlowBoundary::Kind::kSlipWall: {
        const Vec nrm = b.Sf.normalized();
        const double un = u_[P] * nrm.x() + v_[P] * nrm.y();
        bu_[P] -= D * un * nrm.x();
        bv_[P] -= D * un * nrm.y();
        break;
      }
      default: break;
    }
  }
}

void FlowSolver::solve_momentum(const std::vector<double>& su, const std::vector<double>& sv, int& sweeps) {
  GaussSeidelControl ctl;
  ctl.max_sweeps = s_.momentum_sweeps;
  ctl.tolerance = s_.momentum_tolerance;
  ctl.drop = 1e-3;
  double* x[2] = {u_.data(), v_.data()};
  if (!overset_) {
    const double* b[2] = {su.data(), sv.data()};
    sweeps += symmetric_gauss_seidel(M_, 2, b, x, ctl);
    return;
  }
  // the overset rows and right-hand sides in storage kept from step to step
  CsrMatrix& Mo = work_overset_m_;
  with_overset_rows(M_, *overset_, Mo);
  std::vector<double>&bu = work_bu_, &bv = work_bv_;
  bu.assign(su.begin(), su.end());
  bv.assign(sv.begin(), sv.end());
  set_overset_rhs(*overset_, u_, bu);
  set_overset_rhs(*overset_, v_, bv);
  const double* b[2] = {bu.data(), bv.data()};
  sweeps += symmetric_gauss_seidel(Mo, 2, b, x, ctl);
}

void FlowSolver::save(std::ostream& o, bool with_preconditioner) const {
  binary::write(o, t_);
  binary::write(o, std::int64_t(steps_));
  for (const auto* v : {&u_, &v_, &p_, &u0_, &v0_, &u00_, &v00_, &phi_, &phi0_, &phi00_, &bphi_, &bphi0_, &bphi00_, &nu_t_})
    binary::write(o, *v);
  binary::write(o, grad_p_);
  // ∇u as the last step left it, with the wall velocities of that step: recomputing it on
  // load took the wall velocity of whatever motion was set since (a coupling trial's)
  {
    std::vector<Eigen::Vector2d> r0(grad_U_.size()), r1(grad_U_.size());
    for (std::size_t c = 0; c < grad_U_.size(); ++c) {
      r0[c] = grad_U_[c].row(0).transpose();
      r1[c] = grad_U_[c].row(1).transpose();
    }
    binary::write(o, r0);
    binary::write(o, r1);
  }
  // the cell types of the last overset assembly: what the next one compares with to find
  // cells that turn into field cells (a repeated coupling step restores them with the rest)
  std::vector<double> types(prev_type_.size());
  for (std::size_t c = 0; c < types.size(); ++c) types[c] = double(int(prev_type_[c]));
  binary::write(o, std::int64_t(types.size()));
  if (!types.empty()) binary::write(o, types);
  overset_pressure_.save(o, *psolver_, with_preconditioner);
}

void FlowSolver::load(std::istream& i) {
  binary::read(i, t_);
  std::int64_t s = 0;
  binary::read(i, s);
  steps_ = int(s);
  const auto n = std::size_t(mesh_.n_cells), nf = phi_.size(), nb = bphi_.size();
  for (auto* v : {&u_, &v_, &p_, &u0_, &v0_, &u00_, &v00_}) binary::read(i, *v, n);
  for (auto* v : {&phi_, &phi0_, &phi00_}) binary::read(i, *v, nf);
  for (auto* v : {&bphi_, &bphi0_, &bphi00_}) binary::read(i, *v, nb);
  std::int64_t nt = 0;
  binary::read(i, nt);
  nu_t_.resize(std::size_t(nt));
  if (nt) i.read(reinterpret_cast<char*>(nu_t_.data()), std::streamsize(nt * 8));
  binary::read(i, grad_p_, n);
  {
    std::vector<Eigen::Vector2d> r0, r1;
    binary::read(i, r0, n);
    binary::read(i, r1, n);
    for (std::size_t c = 0; c < n; ++c) {
      grad_U_[c].row(0) = r0[c].transpose();
      grad_U_[c].row(1) = r1[c].transpose();
    }
  }
  std::int64_t nt_types = 0;
  binary::read(i, nt_types);
  prev_type_.clear();
  if (nt_types > 0) {
    std::vector<double> types;
    binary::read(i, types, std::size_t(nt_types));
    prev_type_.resize(types.size());
    for (std::size_t c = 0; c < types.size(); ++c) prev_type_[c] = CellType(std::int8_t(types[c]));
  }
  overset_pressure_.load(i, int(n));
}

StepReport FlowSolver::step() {
  StepReport rep;
  const auto n = std::size_t(mesh_.n_cells);
  const double dt = s_.dt_s;
  // shift time levels
  u00_.swap(u0_);
  v00_.swap(v0_);
  u0_ = u_;
  v0_ = v_;
  phi00_.swap(phi0_);
  phi0_ = phi_;
  bphi00_.swap(bphi0_);
  bphi0_ = bphi_;

  // pressure solves only see rAU; with no fixed-pressure face the level is pinned at cell 0
  bool has_fixed_p = false;
  for (const auto& b : bfaces_) has_fixed_p = has_fixed_p || b.kind == FlowBoundary::Kind::kPressureOutlet;

  std::vector<double>&rAU = work_rAU_, &hu = work_hu_, &hv = work_hv_, &phi_star = work_phi_star_,
                      &bphi_star = work_bphi_star_, &rhs = work_rhs_, &face_coef = work_face_coef_,
                      &bface_coef = work_bface_coef_;
  for (auto* v : {&rAU, &hu, &hv, &rhs}) v->resize(n);
  phi_star.resize(phi_.size());
  face_coef.resize(phi_.size());
  bphi_star.resize(bphi_.size());
  bface_coef.assign(bphi_.size(), 0.0);
  FaceMatrix& A = work_A_;
  if (A.diag.size() != n) A.resize(mesh_);
  const int n_outer = std::max(1, s_.outer_correctors);
  for (int outer = 0; outer < n_outer; ++outer) {
    predict_momentum(outer == 0, rep);
    for (int corr = 0; corr < s_.correctors; ++corr)
      piso_corrector(outer + 1 == n_outer && corr + 1 == s_.correctors, has_fixed_p, rep);
  }
  if (!mesh_phi_.empty()) {
    rel_phi_.resize(phi_.size());
    for (std::size_t f = 0; f < phi_.size(); ++f) rel_phi_[f] = phi_[f] - mesh_phi_[f];
    rel_bphi_.resize(bphi_.size());
    for (std::size_t k = 0; k < bphi_.size(); ++k)
      rel_bphi_[k] = bfaces_[k].kind == FlowBoundary::Kind::kWall || bfaces_[k].kind == FlowBoundary::Kind::kOverset
                         ? 0.0
                         : bphi_[k] - bmesh_phi_[k];
  }
  ++steps_;
  t_ += dt;
  update_gradients();

  // diagnostics. The Courant number takes the flux relative to the grid, which is what
  // convection sees: with the absolute flux the thin wall cells of a moving body grid showed
  // |U_grid| Δt/Δr (49 at 0.39 m/s on the Chang grid, first cell 2e-5 m), which stopped the
  // coupled run at its max_courant.
  const std::vector<double>&phi_rel = relative_face_flux(), &bphi_rel = relative_boundary_flux();
  std::vector<double>&div = work_rhs_, &outflow = work_rAU_;
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    double d = 0, o = 0;
    for (int k = rows_.row_start[c]; k < rows_.row_start[c + 1]; ++k) {
      const auto f = std::size_t(rows_.face[std::size_t(k)]);
      d += rows_.owner_side[std::size_t(k)] ? phi_[f] : -phi_[f];
      o += std::abs(phi_rel[f]);
    }
    div[c] = d;
    outflow[c] = o;
  });
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    div[std::size_t(bfaces_[k].cell)] += bphi_[k];
    outflow[std::size_t(bfaces_[k].cell)] += std::abs(bphi_rel[k]);
  }
  double cont = 0;
  for (std::size_t c = 0; c < n; ++c) {
    if (overset_ && overset_->type[c] != CellType::field) continue;
    cont += std::abs(div[c]);
    rep.max_courant = std::max(rep.max_courant, 0.5 * outflow[c] * dt / mesh_.V[c]);
    if (!std::isfinite(u_[c]) || !std::isfinite(v_[c]) || !std::isfinite(p_[c])) rep.finite = false;
  }
  rep.continuity_error = cont;
  rep.time_s = t_;
  if (overset_) {
    fringe_mass_.defect(phi_, rep.fringe_mass_defect_m2ps, rep.fringe_flux_m2ps);
  }
  rep.cells_changed_type = changed_type_;
  return rep;
}

void FlowSolver::predict_momentum(bool first_outer, StepReport& rep) {
  const auto n = std::size_t(mesh_.n_cells);
  // The first outer iteration takes the convecting flux and the explicit parts of the
  // momentum equation (deferred convection correction, non-orthogonal and transposed-stress
  // terms) extrapolated to the new level, 2Xⁿ − Xⁿ⁻¹, or lagged at Xⁿ as OpenFOAM's PISO
  // (FlowSettings::extrapolate_explicit). Further outer iterations (PIMPLE) take them from
  // the iterate Xⁿ⁺¹,ᵏ: converged, that is the fully implicit BDF2 step, second order in time
  // whatever the first guess.
  const bool extrapolate = first_outer && steps_ > 0 && s_.extrapolate_explicit;
  if (!first_outer) update_gradients();
  if (extrapolate) {
    parallel_for(std::size_t(0), n, [&](std::size_t c) {
      u_[c] = 2 * u0_[c] - u00_[c];
      v_[c] = 2 * v0_[c] - v00_[c];
    });
    update_gradients();
  }
  // convecting flux at the new level
  std::vector<double>& phi_conv = work_phi_conv_;
  phi_conv.resize(phi_.size());
  for (std::size_t f = 0; f < phi_.size(); ++f) phi_conv[f] = extrapolate ? 2 * phi0_[f] - phi00_[f] : phi_[f];
  if (!mesh_phi_.empty())
    for (std::size_t f = 0; f < phi_.size(); ++f) phi_conv[f] -= mesh_phi_[f];
  std::vector<double>& bphi_conv = work_bphi_conv_;
  bphi_conv = bphi_;
  if (extrapolate)
    for (std::size_t k = 0; k < bphi_.size(); ++k) bphi_conv[k] = 2 * bphi0_[k] - bphi00_[k];
  for (std::size_t k = 0; k < bphi_.size(); ++k) {
    if (!bmesh_phi_.empty()) bphi_conv[k] -= bmesh_phi_[k];
    // no flow through walls and overset sides relative to their grid
    if (bfaces_[k].kind == FlowBoundary::Kind::kWall || bfaces_[k].kind == FlowBoundary::Kind::kOverset) bphi_conv[k] = 0;
  }
  bphi_.swap(bphi_conv);  // assemble_momentum reads bphi_ as the convecting boundary flux
  assemble_momentum(phi_conv);
  bphi_.swap(bphi_conv);
  M_.diag = aP_;
  rows_.gather(aN_owner_, aN_neigh_, M_);

  if (s_.momentum_predictor) {
    std::vector<Vec>& gp = grad_p_;
    pressure_gradient(gp);
    std::vector<double>&su = work_hu_, &sv = work_hv_;
    su.resize(n);
    sv.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      su[c] = bu_[c] - mesh_.V[c] * gp[c].x();
      sv[c] = bv_[c] - mesh_.V[c] * gp[c].y();
    }
    solve_momentum(su, sv, rep.momentum_sweeps);
  }

}

void FlowSolver::piso_corrector(bool final_corr, bool has_fixed_p, StepReport& rep) {
  const auto n = std::size_t(mesh_.n_cells);
  const double dt = s_.dt_s;
  const bool bdf2 = steps_ > 0;
  std::vector<double>&rAU = work_rAU_, &hu = work_hu_, &hv = work_hv_, &phi_star = work_phi_star_,
                      &bphi_star = work_bphi_star_, &rhs = work_rhs_, &face_coef = work_face_coef_,
                      &bface_coef = work_bface_coef_;
  FaceMatrix& A = work_A_;
  std::vector<Vec>& gp = grad_p_;
  // HbyA = (b − Σ a_N u_N) / a_P
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    double su = bu_[c], sv = bv_[c];
    for (int k = M_.row_start[c]; k < M_.row_start[c + 1]; ++k) {
      const auto o = std::size_t(M_.col[std::size_t(k)]);
      su -= M_.val[std::size_t(k)] * u_[o];
      sv -= M_.val[std::size_t(k)] * v_[o];
    }
    hu[c] = su / aP_[c];
    hv[c] = sv / aP_[c];
    rAU[c] = mesh_.V[c] / aP_[c];
  });
  if (overset_) {
    // A receptor's own (face-based) momentum row is not a balance of its cell: faces to
    // holes and overset sides are missing. Its H/a_P and V/a_P come from its donors, so
    // the flux through a face between a field cell and a receptor is that of the donor grid.
    overset_->interpolate(hu);
    overset_->interpolate(hv);
    overset_->interpolate(rAU);
  }
  // Rhie–Chow flux with the time-step-consistent correction
  parallel_for(std::size_t(0), phi_.size(), [&](std::size_t f) {
    const auto P = std::size_t(mesh_.owner[f]), N = std::size_t(mesh_.neighbour[f]);
    const double w = mesh_.w[f];
    const Vec& S = mesh_.Sf[f];
    const double rAUf = w * rAU[P] + (1 - w) * rAU[N];
    double flux = (w * hu[P] + (1 - w) * hu[N]) * S.x() + (w * hv[P] + (1 - w) * hv[N]) * S.y();
    const double c_old = bdf2 ? 2.0 : 1.0, c_old2 = bdf2 ? -0.5 : 0.0;
    const double u_old_f = c_old * (w * u0_[P] + (1 - w) * u0_[N]) + c_old2 * (w * u00_[P] + (1 - w) * u00_[N]);
    const double v_old_f = c_old * (w * v0_[P] + (1 - w) * v0_[N]) + c_old2 * (w * v00_[P] + (1 - w) * v00_[N]);
    flux += rAUf / dt * ((c_old * phi0_[f] + c_old2 * phi00_[f]) - (u_old_f * S.x() + v_old_f * S.y()));
    phi_star[f] = flux;
    face_coef[f] = rAUf * S.squaredNorm() / S.dot(mesh_.d[f]);
  });
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    const auto& b = bfaces_[k];
    const auto P = std::size_t(b.cell);
    switch (b.kind) {
      case FlowBoundary::Kind::kVelocityInlet: bphi_star[k] = b.U.dot(b.Sf); break;
      case FlowBoundary::Kind::kWall: bphi_star[k] = b.U.dot(b.Sf); break;  // a moving wall's grid flux
      case FlowBoundary::Kind::kSlipWall:
      case FlowBoundary::Kind::kOverset: bphi_star[k] = 0; break;
      default:
        bphi_star[k] = hu[P] * b.Sf.x() + hv[P] * b.Sf.y();
        bface_coef[k] = rAU[P] * b.Sf.norm() / b.d;
    }
  }
  // −∇·(rAU ∇p) = −∇·φ*  (SPD form)
  parallel_for(std::size_t(0), phi_.size(), [&](std::size_t f) { A.off[f] = -face_coef[f]; });
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    double d = 0, r = 0;
    for (int k = rows_.row_start[c]; k < rows_.row_start[c + 1]; ++k) {
      const auto f = std::size_t(rows_.face[std::size_t(k)]);
      d += face_coef[f];
      r += rows_.owner_side[std::size_t(k)] ? -phi_star[f] : phi_star[f];
    }
    A.diag[c] = d;
    rhs[c] = r;
  });
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    const auto P = std::size_t(bfaces_[k].cell);
    rhs[P] -= bphi_star[k];
    if (bfaces_[k].kind == FlowBoundary::Kind::kPressureOutlet) {
      A.diag[P] += bface_coef[k];
      rhs[P] += bface_coef[k] * bfaces_[k].p;
    }
  }
  if (!has_fixed_p && !overset_) {
    // pin cell 0 to its current value, keeping the matrix symmetric
    const double p_ref = p_[0];
    for (const auto& [f, sign] : cell_faces_[0]) {
      const auto fi = std::size_t(f);
      const std::size_t o = sign > 0 ? std::size_t(mesh_.neighbour[fi]) : std::size_t(mesh_.owner[fi]);
      rhs[o] -= A.off[fi] * p_ref;
      A.off[fi] = 0;
    }
    A.diag[0] = 1;
    rhs[0] = p_ref;
  }
  const double ptol = final_corr ? s_.pressure.tolerance : s_.pressure_tolerance_nonfinal;
  LinearSolveReport lr;
  if (!overset_) {
    lr = psolver_->solve(A, rhs, p_, ptol);
  } else {
    // Field rows keep their couplings to receptors (implicit overset); receptor rows are
    // p_r − Σ w p_d = 0, hole rows p_h = 0 (set_overset). The multigrid's coarse levels come
    // from the symmetric stand-in of OversetCoarseOperator with this matrix's values.
    const OversetAssembly& a = *overset_;
    for (std::size_t c = 0; c < n; ++c)
      if (a.type[c] != CellType::field) rhs[c] = receptor_of_[c] >= 0 ? 0.0 : p_[c];
    const OversetPressureHierarchy::Operator op = overset_pressure_.prepare(A, rows_, a, *psolver_);
    // The fringe mass correction in the final corrector only: in a non-final one the defect
    // row holds only to that solve's loose tolerance (1e-2), and the heaving cylinder's lift
    // then grew a step-to-step oscillation of ±0.04 within 1.5 s (docs/overset.md).
    // A non-final corrector keeps the receptor offsets the present pressure has (those of
    // the last final corrector): with zero there, the solve started from a residual that
    // alternated 0.3 / 3 of ‖b‖ step to step as λ did.
    if (!final_corr && fringe_mass_.active()) fringe_mass_.keep_offsets(overset_pressure_.receptor_scale(), p_, rhs);
    lr = !fringe_mass_.active() || !final_corr
             ? psolver_->solve_nonsymmetric(op.matrix, op.coarse, rhs, p_, ptol, nullptr, &overset_pressure_.colours())
             : fringe_mass_.solve(*psolver_, op.matrix, op.coarse, overset_pressure_.receptor_scale(),
                                  overset_pressure_.colours(), rhs, phi_star, face_coef, ptol, p_,
                                  rep.fringe_pressure_offset_m2ps2);
  }
  rep.pressure_iterations += lr.iterations;
  rep.pressure_residual = lr.final_residual;
  if (final_corr) rep.pressure_converged = lr.converged;
  // conservative flux and cell velocity corrections
  parallel_for(std::size_t(0), phi_.size(), [&](std::size_t f) {
    const auto P = std::size_t(mesh_.owner[f]), N = std::size_t(mesh_.neighbour[f]);
    phi_[f] = phi_star[f] - face_coef[f] * (p_[N] - p_[P]);
  });
  for (std::size_t k = 0; k < bfaces_.size(); ++k) {
    const auto& b = bfaces_[k];
    bphi_[k] = b.kind == FlowBoundary::Kind::kPressureOutlet
                   ? bphi_star[k] - bface_coef[k] * (b.p - p_[std::size_t(b.cell)])
                   : bphi_star[k];
  }
  pressure_gradient(gp);
  parallel_for(std::size_t(0), n, [&](std::size_t c) {
    if (overset_ && overset_->type[c] == CellType::hole) return;
    u_[c] = hu[c] - rAU[c] * gp[c].x();
    v_[c] = hv[c] - rAU[c] * gp[c].y();
  });
  apply_overset_to_velocity();
}

}  // namespace panto::hifi
