#include "hifi/flow/forces.h"

#include <stdexcept>

namespace panto::hifi {

using Vec = Eigen::Vector2d;

BodyForce body_force(const FlowSolver& flow, const std::string& patch_name, double rho, double nu,
                     const std::vector<double>& nu_t) {
  const Mesh& m = flow.mesh();
  const Patch* p = m.patch(patch_name);
  if (!p) throw std::invalid_argument("no patch '" + patch_name + "' in the mesh");
  // a no-slip wall moves with its grid plus its own prescribed velocity (a lid): the shear is
  // that of the velocity relative to both
  const FlowBoundary* bc = flow.boundary(patch_name);
  const Vec wall_mps = bc && bc->kind == FlowBoundary::Kind::kWall ? bc->U_mps : Vec::Zero();
  BodyForce F;
  for (std::size_t k = 0; k < p->size(); ++k) {
    const auto c = std::size_t(p->cell[k]);
    const Vec& S = p->Sf[k];
    const double pf = flow.p()[c] + flow.pressure_gradient()[c].dot(p->Cf[k] - m.C[c]);
    F.pressure_N_per_m += rho * pf * S;
    const Vec n = S.normalized();
    const double d = std::max(1e-300, (p->Cf[k] - m.C[c]).dot(n));
    // velocity relative to the wall, which moves with its grid (a body grid in motion)
    const Vec u = Vec(flow.u()[c], flow.v()[c]) - flow.grid_velocity(int(c)) - wall_mps;
    const Vec ut = u - u.dot(n) * n;
    const double nu_eff = nu + (nu_t.empty() ? 0.0 : nu_t[c]);
    // traction on the body: μ ∂u_t/∂n towards the fluid; the fluid drags the body along u_t
    F.viscous_N_per_m += rho * nu_eff * ut / d * S.norm();
  }
  return F;
}

SurfacePressure surface_pressure(const FlowSolver& flow, const std::string& patch_name, double p_inf,
                                 double U_inf) {
  const Mesh& m = flow.mesh();
  const Patch* p = m.patch(patch_name);
  if (!p) throw std::invalid_argument("no patch '" + patch_name + "' in the mesh");
  SurfacePressure sp;
  double s = 0;
  for (std::size_t k = 0; k < p->size(); ++k) {
    const auto c = std::size_t(p->cell[k]);
    s += 0.5 * p->Sf[k].norm();
    sp.arclength_m.push_back(s);
    s += 0.5 * p->Sf[k].norm();
    sp.x_m.push_back(p->Cf[k].x());
    sp.y_m.push_back(p->Cf[k].y());
    const double pf = flow.p()[c] + flow.pressure_gradient()[c].dot(p->Cf[k] - m.C[c]);
    sp.cp.push_back((pf - p_inf) / (0.5 * U_inf * U_inf));
  }
  return sp;
}

}  // namespace panto::hifi
