// One transported scalar on the mesh (k, ω, a passive scalar):
//   ∂φ/∂t + ∇·(F φ) − ∇·(Γ ∇φ) = S_u + S_p φ,   S_p ≤ 0 (implicit sink)
// BDF2 (Euler on the first step, and in cells where BDF2's explicit part would fall below the
// floor), bounded upwind convection with an optional limited
// deferred correction, orthogonal-part implicit diffusion, symmetric Gauss–Seidel solve. Cells
// can be held at a given value (the wall-adjacent ω of SST). Values stay ≥ `floor`.
#pragma once

#include <string>
#include <vector>

#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/grid/mesh.h"
#include "hifi/overset/overset.h"

namespace panto::hifi {

struct ScalarBoundary {
  enum class Kind { kFixedValue, kZeroGradient, kInletOutlet };  ///< inletOutlet: fixed on inflow, zero-gradient on outflow
  Kind kind = Kind::kZeroGradient;
  double value = 0;
};

class ScalarTransport {
 public:
  /// `patch_bc[p]` is the condition of mesh.patches[p].
  ScalarTransport(const Mesh& mesh, std::vector<ScalarBoundary> patch_bc, double floor);

  void initialise(double value);
  void initialise(const std::vector<double>& values);
  /// Advances one step of Δt with the face fluxes (internal and per-patch boundary fluxes),
  /// the face diffusivity from the cell diffusivity `gamma`, and the cell sources S_u, S_p
  /// (per unit volume). `fixed` (optional) holds cells at `fixed_value`. Returns the number
  /// of Gauss–Seidel sweeps.
  int step(double dt_s, bool bdf2, const std::vector<double>& phi,
           const std::vector<std::vector<double>>& boundary_phi, const std::vector<double>& gamma,
           const std::vector<double>& Su, const std::vector<double>& Sp,
           const std::vector<char>* fixed = nullptr, const std::vector<double>* fixed_value = nullptr);

  /// Overset: receptor rows φ_r − Σ w φ_d = 0 and held holes (null: none).
  void set_overset(const OversetAssembly* a) { overset_ = a; }
  void save(std::ostream& out) const;
  void load(std::istream& in);
  const std::vector<double>& values() const { return x_; }
  std::vector<double>& values() { return x_; }
  /// Gauss gradient with the boundary values of the last step.
  void gradient(std::vector<Eigen::Vector2d>& g) const;

 private:
  double boundary_value(std::size_t patch, std::size_t k, double flux) const;
  const Mesh& m_;
  std::vector<ScalarBoundary> bc_;
  double floor_;
  std::vector<double> x_, x0_, x00_;
  RowPattern rows_;
  CsrMatrix A_;
  std::vector<double> aP_, b_, aO_, aN_, net_;  // work of a step
  const OversetAssembly* overset_ = nullptr;
};

}  // namespace panto::hifi
