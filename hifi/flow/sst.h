// Menter's SST k–ω model, the 2003 form (Menter, Kuntz & Langtry 2003, "Ten years of
// industrial experience with the SST turbulence model"), with the coefficients of
// OpenFOAM's kOmegaSST (HIFI_NOTES.md §2):
//   ν_t = a1 k / max(a1 ω, S F2),  S = √(2 S_ij S_ij)
//   ∂k/∂t + ∇·(φk) = ∇·((ν + σ_k ν_t)∇k) + P̃_k − β* ω k,   P̃_k = min(ν_t S², c1 β* k ω)
//   ∂ω/∂t + ∇·(φω) = ∇·((ν + σ_ω ν_t)∇ω) + γ min(S², c1 β* k ω/ν_t) − β ω²
//                    + 2 (1 − F1) σ_ω2 ∇k·∇ω / ω
// with σ, β, γ blended by F1. Walls: k = 0, and ω in the wall-adjacent cells held at the
// viscous-sublayer value 6ν/(β1 d²) (d: distance of the cell centre to the wall), as
// OpenFOAM's omegaWallFunction. Inlets: k = 3/2 (I U)², ω = √k/(C_μ^¼ ℓ). Outlets: zero
// gradient (inflow faces take the inlet values). Valid for attached and separated flows at
// high Reynolds number with y⁺ ≲ 1 at the wall. The momentum equation carries the full
// turbulent stress, ∇·(ν_eff (∇u + ∇uᵀ)) (FlowSolver).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hifi/flow/flow_solver.h"
#include "hifi/flow/scalar_transport.h"

namespace panto::hifi {

struct SstCoefficients {
  double alpha_k1 = 0.85, alpha_k2 = 1.0, alpha_w1 = 0.5, alpha_w2 = 0.856;
  double beta1 = 0.075, beta2 = 0.0828, beta_star = 0.09;
  double gamma1 = 5.0 / 9.0, gamma2 = 0.44;
  double a1 = 0.31, b1 = 1.0, c1 = 10.0;
};

struct SstInlet {
  double turbulence_intensity = 0.01;  ///< I = u'/U
  double length_scale_m = 0.01;        ///< ℓ
  double speed_mps = 1.0;
  double k() const { return 1.5 * (turbulence_intensity * speed_mps) * (turbulence_intensity * speed_mps); }
  double omega() const;
};

class SstModel {
 public:
  /// `wall_patches` are the no-slip patches; `inlet_patches` take the inlet k, ω on inflow.
  SstModel(const Mesh& mesh, double nu_m2ps, const std::vector<std::string>& wall_patches,
           SstInlet inlet, SstCoefficients coeffs = {});
  /// Exact distance of each cell centre to the nearest wall face segment.
  static std::vector<double> wall_distance(const Mesh& mesh, const std::vector<std::string>& wall_patches);

  void initialise();
  /// Advances k and ω over the flow solver's last step and sets its eddy viscosity.
  void step(FlowSolver& flow);
  /// Recomputes the wall distance from the mesh as it is now: call it after a body grid moved,
  /// since the cells of the other grids (the background) change their distance to its wall.
  void update_wall_distance() { y_ = wall_distance(m_, walls_); }
  /// Overset: k and ω get receptor rows (null: none).
  void set_overset(const OversetAssembly* a) {
    k_->set_overset(a);
    w_->set_overset(a);
  }
  void save(std::ostream& out) const;
  void load(std::istream& in);
  const std::vector<double>& k() const { return k_->values(); }
  const std::vector<double>& omega() const { return w_->values(); }
  const std::vector<double>& nu_t() const { return nu_t_; }
  const std::vector<double>& wall_distance() const { return y_; }

 private:
  void update_nu_t(const std::vector<Eigen::Matrix2d>& gradU);
  const Mesh& m_;
  double nu_;
  SstInlet inlet_;
  SstCoefficients c_;
  std::vector<std::string> walls_;
  std::vector<double> y_, nu_t_, F1_;
  std::vector<char> wall_cell_;
  std::vector<double> wall_omega_;
  std::unique_ptr<ScalarTransport> k_, w_;
  int steps_ = 0;
};

}  // namespace panto::hifi
