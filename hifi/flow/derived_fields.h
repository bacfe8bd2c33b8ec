// Fields derived from the velocity gradient per cell, for output and images: the vorticity and
// the Q-criterion of Hunt, Wray & Moin (1988, "Eddies, streams, and convergence zones in
// turbulent flows", CTR-S88), Q > 0 where rotation dominates strain.
//
// With G = ∇U (G(0,1) = ∂u/∂y), S = ½(G + Gᵀ), Ω = ½(G − Gᵀ):
//   ω_z = ∂v/∂x − ∂u/∂y,   Q = ½(|Ω|² − |S|²)   (Frobenius norms).
// In 2D |Ω|² = ½ω_z², so Q = ¼ω_z² − ½|S|², and for ∇·U = 0 (tr G = 0) Q = det G; nothing
// here assumes ∇·U = 0.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace panto::hifi {

/// ω_z, 1/s, and Q, 1/s², per cell of the velocity gradients G (FlowSolver::velocity_gradient()).
void derived_fields(const std::vector<Eigen::Matrix2d>& G, std::vector<double>& vorticity_1ps,
                    std::vector<double>& Q_1ps2);

}  // namespace panto::hifi
