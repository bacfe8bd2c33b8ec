#include "hifi/flow/sst.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/binary_io.h"
#include "hifi/linalg/csr_matrix.h"

namespace panto::hifi {

using Vec = Eigen::Vector2d;

double SstInlet::omega() const { return std::sqrt(k()) / (std::pow(0.09, 0.25) * length_scale_m); }

std::vector<double> SstModel::wall_distance(const Mesh& m, const std::vector<std::string>& walls) {
  std::vector<std::pair<Vec, Vec>> segs;  // face end points, from centre ± half the tangent
  for (const auto& name : walls) {
    const Patch* p = m.patch(name);
    if (!p) continue;
    for (std::size_t k = 0; k < p->size(); ++k) {
      const Vec t(-p->Sf[k].y(), p->Sf[k].x());  // tangent of length |S|
      segs.push_back({p->Cf[k] - 0.5 * t, p->Cf[k] + 0.5 * t});
    }
  }
  std::vector<double> y(std::size_t(m.n_cells), 1e30);
  parallel_for(0, m.n_cells, [&](int c) {
    const Vec& x = m.C[std::size_t(c)];
    double best = 1e30;
    for (const auto& [a, b] : segs) {
      const Vec ab = b - a;
      const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * ab - x).squaredNorm());
    }
    y[std::size_t(c)] = std::sqrt(best);
  });
  return y;
}

SstModel::SstModel(const Mesh& mesh, double nu, const std::vector<std::string>& walls, SstInlet inlet,
                   SstCoefficients coeffs)
    : m_(mesh), nu_(nu), inlet_(inlet), c_(coeffs), walls_(walls) {
  y_ = wall_distance(mesh, walls);
  const std::set<std::string> wall_set(walls.begin(), walls.end());
  std::vector<ScalarBoundary> kb, wb;
  const auto n = std::size_t(mesh.n_cells);
  wall_cell_.assign(n, 0);
  wall_omega_.assign(n, 0.0);
  for (const auto& p : mesh.patches) {
    if (wall_set.count(p.name)) {
      kb.push_back({ScalarBoundary::Kind::kFixedValue, 0.0});
      wb.push_back({ScalarBoundary::Kind::kZeroGradient, 0.0});
      for (std::size_t k = 0; k < p.size(); ++k) {
        const auto c = std::size_t(p.cell[k]);
        wall_cell_[c] = 1;
        const double d = std::max(y_[c], 1e-12);
        // The viscous sublayer's ω = 6ν/(β₁y²) at the cell centre, as OpenFOAM's omegaWallFunction
        // below y⁺_lam. Menter's 10 · 6ν/(β₁Δy₁²) is a value for the wall itself: held at the
        // centres it made ω jump ~90× to the second row, where the cross-diffusion sink
        // drove ω to its floor and then, divided by it, to 1e13 within a few steps; k died
        // everywhere near the body and the flow was in effect laminar (docs/VALIDATION.md).
        wall_omega_[c] = std::max(wall_omega_[c], 6 * nu / (c_.beta1 * d * d));
      }
    } else {
      kb.push_back({ScalarBoundary::Kind::kInletOutlet, inlet.k()});
      wb.push_back({ScalarBoundary::Kind::kInletOutlet, inlet.omega()});
    }
  }
  k_ = std::make_unique<ScalarTransport>(mesh, kb, 1e-14);
  w_ = std::make_unique<ScalarTransport>(mesh, wb, 1e-10);
  nu_t_.assign(n, 0.0);
  F1_.assign(n, 1.0);
}

void SstModel::save(std::ostream& o) const {
  k_->save(o);
  w_->save(o);
  binary::write(o, nu_t_);
  binary::write(o, std::int64_t(steps_));
}

void SstModel::load(std::istream& i) {
  k_->load(i);
  w_->load(i);
  binary::read(i, nu_t_, std::size_t(m_.n_cells));
  std::int64_t s = 0;
  binary::read(i, s);
  steps_ = int(s);
}

void SstModel::initialise() {
  k_->initialise(inlet_.k());
  std::vector<double> w(std::size_t(m_.n_cells), inlet_.omega());
  for (std::size_t c = 0; c < w.size(); ++c)
    if (wall_cell_[c]) w[c] = wall_omega_[c];
  w_->initialise(w);
  for (std::size_t c = 0; c < nu_t_.size(); ++c) nu_t_[c] = k_->values()[c] / w_->values()[c];
  steps_ = 0;
}

void SstModel::update_nu_t(const std::vector<Eigen::Matrix2d>& G) {
  const auto& k = k_->values();
  const auto& w = w_->values();
  for (std::size_t c = 0; c < nu_t_.size(); ++c) {
    const Eigen::Matrix2d S = 0.5 * (G[c] + G[c].transpose());
    const double Smag = std::sqrt(2 * (S.array() * S.array()).sum());
    const double d = std::max(y_[c], 1e-12);
    const double arg2 = std::max(2 * std::sqrt(k[c]) / (c_.beta_star * w[c] * d), 500 * nu_ / (d * d * w[c]));
    const double F2 = std::tanh(arg2 * arg2);
    nu_t_[c] = c_.a1 * k[c] / std::max(c_.a1 * w[c], c_.b1 * F2 * Smag);
  }
}

void SstModel::step(FlowSolver& flow) {
  const auto n = std::size_t(m_.n_cells);
  const auto& G = flow.velocity_gradient();
  const auto& k = k_->values();
  const auto& w = w_->values();
  std::vector<Vec> gk, gw;
  k_->gradient(gk);
  w_->gradient(gw);
  std::vector<double> Sk(n), Spk(n), Sw(n), Spw(n), Gk(n), Gw(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double d = std::max(y_[c], 1e-12);
    const double CDkw = std::max(2 * c_.alpha_w2 / w[c] * gk[c].dot(gw[c]), 1e-10);
    const double arg1 = std::min(std::max(std::sqrt(k[c]) / (c_.beta_star * w[c] * d), 500 * nu_ / (d * d * w[c])),
                                 4 * c_.alpha_w2 * k[c] / (CDkw * d * d));
    const double arg1_2 = arg1 * arg1;
    const double F1 = std::tanh(arg1_2 * arg1_2);
    F1_[c] = F1;
    auto blend = [F1](double a, double b) { return F1 * a + (1 - F1) * b; };
    const Eigen::Matrix2d S = 0.5 * (G[c] + G[c].transpose());
    const double S2 = 2 * (S.array() * S.array()).sum();
    const double Pk = std::min(nu_t_[c] * S2, c_.c1 * c_.beta_star * k[c] * w[c]);
    const double beta = blend(c_.beta1, c_.beta2), gamma = blend(c_.gamma1, c_.gamma2);
    Sk[c] = Pk;
    Spk[c] = -c_.beta_star * w[c];
    const double Pw = gamma * std::min(S2, c_.c1 * c_.beta_star * k[c] * w[c] / std::max(nu_t_[c], 1e-300));
    const double cross = (1 - F1) * 2 * c_.alpha_w2 * gk[c].dot(gw[c]) / w[c];
    Sw[c] = Pw + std::max(cross, 0.0);
    Spw[c] = -beta * w[c] + std::min(cross, 0.0) / w[c];
    Gk[c] = nu_ + blend(c_.alpha_k1, c_.alpha_k2) * nu_t_[c];
    Gw[c] = nu_ + blend(c_.alpha_w1, c_.alpha_w2) * nu_t_[c];
  }
  // boundary fluxes per patch
  std::vector<std::vector<double>> bphi;
  std::size_t off = 0;
  for (const auto& p : m_.patches) {
    bphi.emplace_back(flow.relative_boundary_flux().begin() + long(off),
                      flow.relative_boundary_flux().begin() + long(off + p.size()));
    off += p.size();
  }
  const bool bdf2 = steps_ > 0;
  const double dt = flow.dt_s();
  // k and ω are convected relative to moving grids (ALE), like momentum
  w_->step(dt, bdf2, flow.relative_face_flux(), bphi, Gw, Sw, Spw, &wall_cell_, &wall_omega_);
  k_->step(dt, bdf2, flow.relative_face_flux(), bphi, Gk, Sk, Spk);
  ++steps_;
  update_nu_t(G);
  flow.set_eddy_viscosity(nu_t_);
}

}  // namespace panto::hifi
