// The fringe mass correction of an overset pressure solve (FlowSettings::fringe_mass_correction,
// docs/overset.md): per component grid, the net flux out of its field cells through its fringe
// (the faces to its own receptors and holes), and the pressure offset λ of its receptor rows
// (p_r − Σ w p_d = λ) that makes that flux vanish, solved for with the pressure as one bordered
// system. Without it the background's fringe around the holes passes a net flux that the
// outlet takes up: a source inside the body grid's region that changes as the fringe moves.
//
// It holds what an assembly fixes: the fringe faces of each component, oriented out of the
// field cell, and the components corrected (those with receptors and an outlet; a closed
// component, a body grid of walls and its fringe, has its defect fixed by the continuity of its
// field cells already). FlowSolver owns one and sets it per assembly.
#pragma once

#include <cstddef>
#include <vector>

#include "hifi/grid/mesh.h"
#include "hifi/linalg/csr_matrix.h"
#include "hifi/linalg/pressure_solver.h"
#include "hifi/overset/overset.h"

namespace panto::hifi {

class FringeMassCorrection {
 public:
  /// The fringe faces of assembly `a` on `mesh` (both must outlive their use here), and with
  /// `enabled` the components to correct: those with receptors and one of `outlet_cells` (the
  /// cells of fixed-pressure boundary faces).
  void set_assembly(const Mesh& mesh, const OversetAssembly& a, bool enabled, const std::vector<int>& outlet_cells);
  /// Some component is corrected.
  bool active() const { return !components_.empty(); }
  /// Per component: the net flux `phi` passes out of its field cells through its fringe, and
  /// the sum of |φ| over those faces.
  void defect(const std::vector<double>& phi, std::vector<double>& defect, std::vector<double>& magnitude) const;
  /// Per corrected component: the mean offset p_r − Σ w p_d of its receptors in pressure `p`
  /// (λ of the last final corrector, as far as the new receptors allow).
  std::vector<double> receptor_offsets(const std::vector<double>& p) const;
  /// Sets the receptor rows of `rhs` (rows scaled by `receptor_scale`) to the offsets `p` has:
  /// a solve without the correction that keeps them.
  void keep_offsets(const std::vector<double>& receptor_scale, const std::vector<double>& p,
                    std::vector<double>& rhs) const;
  /// Solves the bordered system for the pressure `p` (its start value on entry) and the
  /// corrected components' offsets, written per component to `offsets` (zero for the others).
  /// `A` is the overset pressure matrix with receptor rows scaled by `receptor_scale`, `coarse`
  /// and `colours` as PressureSolver::solve_nonsymmetric takes them; `phi_star` and `face_coef`
  /// the predicted fluxes and face coefficients of the corrector, φ = φ* − a_f (p_N − p_P).
  LinearSolveReport solve(PressureSolver& solver, const CsrMatrix& A, const CsrMatrix* coarse,
                          const std::vector<double>& receptor_scale, const Colouring& colours,
                          const std::vector<double>& rhs, const std::vector<double>& phi_star,
                          const std::vector<double>& face_coef, double tolerance, std::vector<double>& p,
                          std::vector<double>& offsets);

 private:
  struct FringeFace {
    int face;
    int component;
    double sign;  // +1: the owner is the field cell
  };
  const Mesh* mesh_ = nullptr;
  const OversetAssembly* assembly_ = nullptr;
  std::vector<FringeFace> fringe_faces_;
  std::size_t component_count_ = 0;
  std::vector<int> components_;   // components whose fringe defect is corrected
  std::vector<double> work_x_;    // the pressure and the components' offsets λ
};

}  // namespace panto::hifi
