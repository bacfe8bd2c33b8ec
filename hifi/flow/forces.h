// Forces on a body from the flow: pressure plus viscous traction integrated over its wall
// faces, per unit span (2D). The face pressure is extrapolated from the wall cell with the
// cell gradient, p_f = p_P + ∇p_P·(x_f − x_P); the wall shear is the one-sided difference
// μ_eff (u_P − u_wall)_t / d (d: centre-to-wall distance, valid for y⁺ ≲ 1).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hifi/flow/flow_solver.h"

namespace panto::hifi {

struct BodyForce {
  Eigen::Vector2d pressure_N_per_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d viscous_N_per_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d total() const { return pressure_N_per_m + viscous_N_per_m; }
};

/// Force on the faces of `patch` (density ρ turns kinematic into physical quantities).
/// `nu_eff` per cell (ν + ν_t); empty for laminar.
BodyForce body_force(const FlowSolver& flow, const std::string& patch, double density_kg_per_m3,
                     double nu_m2ps, const std::vector<double>& nu_t = {});

/// Surface pressure coefficient Cp = (p_f − p∞)/(½ U∞²) at each face of the patch, with the
/// face centres and the arclength along the patch.
struct SurfacePressure {
  std::vector<double> arclength_m, x_m, y_m, cp;
};
SurfacePressure surface_pressure(const FlowSolver& flow, const std::string& patch, double p_inf_m2ps2,
                                 double U_inf_mps);

}  // namespace panto::hifi
