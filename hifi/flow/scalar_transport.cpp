#include "hifi/flow/scalar_transport.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/binary_io.h"

namespace panto::hifi {

ScalarTransport::ScalarTransport(const Mesh& mesh, std::vector<ScalarBoundary> patch_bc, double floor)
    : m_(mesh), bc_(std::move(patch_bc)), floor_(floor) {
  if (bc_.size() != m_.patches.size())
    throw std::invalid_argument("ScalarTransport: one boundary condition per patch expected");
  rows_ = RowPattern::of(m_);
  A_ = rows_.matrix();
  initialise(floor);
}

void ScalarTransport::save(std::ostream& o) const {
  for (const auto* v : {&x_, &x0_, &x00_}) binary::write(o, *v);
}

void ScalarTransport::load(std::istream& i) {
  for (auto* v : {&x_, &x0_, &x00_}) binary::read(i, *v, std::size_t(m_.n_cells));
}

void ScalarTransport::initialise(double value) { initialise(std::vector<double>(std::size_t(m_.n_cells), value)); }

void ScalarTransport::initialise(const std::vector<double>& values) {
  x_ = x0_ = x00_ = values;
}

double ScalarTransport::boundary_value(std::size_t p, std::size_t k, double flux) const {
  const auto& b = bc_[p];
  const double xP = x_[std::size_t(m_.patches[p].cell[k])];
  switch (b.kind) {
    case ScalarBoundary::Kind::kFixedValue: return b.value;
    case ScalarBoundary::Kind::kInletOutlet: return flux < 0 ? b.value : xP;
    default: return xP;
  }
}

void ScalarTransport::gradient(std::vector<Eigen::Vector2d>& g) const {
  g.assign(std::size_t(m_.n_cells), Eigen::Vector2d::Zero());
  for (int f = 0; f < m_.n_faces(); ++f) {
    const auto P = std::size_t(m_.owner[std::size_t(f)]), N = std::size_t(m_.neighbour[std::size_t(f)]);
    const double w = m_.w[std::size_t(f)];
    const double xf = w * x_[P] + (1 - w) * x_[N];
    g[P] += xf * m_.Sf[std::size_t(f)];
    g[N] -= xf * m_.Sf[std::size_t(f)];
  }
  for (std::size_t p = 0; p < m_.patches.size(); ++p)
    for (std::size_t k = 0; k < m_.patches[p].size(); ++k)
      g[std::size_t(m_.patches[p].cell[k])] += boundary_value(p, k, 0.0) * m_.patches[p].Sf[k];
  for (int c = 0; c < m_.n_cells; ++c) g[std::size_t(c)] /= m_.V[std::size_t(c)];
}

int ScalarTransport::step(double dt, bool bdf2, const std::vector<double>& phi,
                          const std::vector<std::vector<double>>& bphi, const std::vector<double>& gamma,
                          const std::vector<double>& Su, const std::vector<double>& Sp,
                          const std::vector<char>* fixed, const std::vector<double>* fixed_value) {
  const auto n = std::size_t(m_.n_cells);
  x00_ = x0_;
  x0_ = x_;
  std::vector<double>&aP = aP_, &b = b_, &aO = aO_, &aN = aN_, &net = net_;
  aP.assign(n, 0.0);
  b.assign(n, 0.0);
  aO.resize(std::size_t(m_.n_faces()));
  aN.resize(std::size_t(m_.n_faces()));
  for (std::size_t c = 0; c < n; ++c) {
    const double V = m_.V[c];
    // BDF2 is not positivity-preserving: where the scalar fell fast (xⁿ⁻¹ > 4xⁿ) its
    // explicit part 2xⁿ − ½xⁿ⁻¹ is negative, the solve would go below the floor and be clipped
    // to it. For k and ω that is fatal: an ω at its floor (1e-10) next to cells at 1e3 made
    // the cross-diffusion term, divided by ω, a source of 1e13 on the next step, and k died
    // around the body (the impulsive start of the Lyn square, docs/VALIDATION.md). Those
    // cells take the implicit Euler step instead, which keeps the solution above the floor.
    const double bdf2_explicit = 2 * x0_[c] - 0.5 * x00_[c];
    if (bdf2 && bdf2_explicit >= floor_) {
      aP[c] += 1.5 * V / dt;
      b[c] += V / dt * bdf2_explicit;
    } else {
      aP[c] += V / dt;
      b[c] += V / dt * x0_[c];
    }
    aP[c] -= std::min(0.0, Sp[c]) * V;
    b[c] += Su[c] * V;
  }
  for (int f = 0; f < m_.n_faces(); ++f) {
    const auto fi = std::size_t(f);
    const auto P = std::size_t(m_.owner[fi]), N = std::size_t(m_.neighbour[fi]);
    const double F = phi[fi];
    const Eigen::Vector2d& S = m_.Sf[fi];
    const double w = m_.w[fi];
    const double D = (w * gamma[P] + (1 - w) * gamma[N]) * S.squaredNorm() / S.dot(m_.d[fi]);
    aP[P] += std::max(F, 0.0) + D;
    aP[N] += std::max(-F, 0.0) + D;
    aO[fi] = -std::max(-F, 0.0) - D;
    aN[fi] = -std::max(F, 0.0) - D;
    // conservative form: subtract the cell's net outflow so that a uniform field stays uniform
  }
  net.assign(n, 0.0);
  for (int f = 0; f < m_.n_faces(); ++f) {
    net[std::size_t(m_.owner[std::size_t(f)])] += phi[std::size_t(f)];
    net[std::size_t(m_.neighbour[std::size_t(f)])] -= phi[std::size_t(f)];
  }
  for (std::size_t p = 0; p < m_.patches.size(); ++p) {
    const Patch& pt = m_.patches[p];
    for (std::size_t k = 0; k < pt.size(); ++k) {
      const auto P = std::size_t(pt.cell[k]);
      const double F = bphi[p][k];
      net[P] += F;
      const auto& bc = bc_[p];
      const bool fixed_face = bc.kind == ScalarBoundary::Kind::kFixedValue ||
                              (bc.kind == ScalarBoundary::Kind::kInletOutlet && F < 0);
      if (F >= 0) {
        aP[P] += F;
      } else {
        b[P] -= F * (fixed_face ? bc.value : x_[P]);
        if (!fixed_face) aP[P] += F;  // zero gradient inflow: face value = x_P
      }
      if (bc.kind == ScalarBoundary::Kind::kFixedValue) {
        const double d = std::max(1e-300, (pt.Cf[k] - m_.C[P]).dot(pt.Sf[k].normalized()));
        const double D = gamma[P] * pt.Sf[k].norm() / d;
        aP[P] += D;
        b[P] += D * bc.value;
      }
    }
  }
  // −(∇·F) φ_P keeps the equation conservative for fluxes that are not exactly solenoidal
  for (std::size_t c = 0; c < n; ++c) aP[c] -= net[c];
  for (std::size_t c = 0; c < n; ++c) aP[c] = std::max(aP[c], 1e-300);

  GaussSeidelControl ctl;
  // Tighter than the momentum equation's rule: with 1e-8 and a drop of 1e-3 the paper's
  // square cylinder (Re 3.1e5, Courant ~ 50 at the corners) diverged after 300 steps.
  ctl.max_sweeps = 100;
  ctl.tolerance = 1e-10;
  ctl.drop = 1e-4;
  ctl.floor = floor_;
  ctl.fixed = fixed;
  ctl.fixed_value = fixed_value;
  A_.diag = aP;
  rows_.gather(aO, aN, A_);
  double* xx[1] = {x_.data()};
  if (overset_) {
    const CsrMatrix R = with_overset_rows(A_, *overset_);
    set_overset_rhs(*overset_, x_, b);
    const double* bb[1] = {b.data()};
    return symmetric_gauss_seidel(R, 1, bb, xx, ctl);
  }
  const double* bb[1] = {b.data()};
  const int sweeps = symmetric_gauss_seidel(A_, 1, bb, xx, ctl);
  return sweeps;
}

}  // namespace panto::hifi
