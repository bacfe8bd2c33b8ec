#include "hifi/flow/fringe_mass_correction.h"

#include <algorithm>
#include <cmath>

namespace panto::hifi {

void FringeMassCorrection::set_assembly(const Mesh& mesh, const OversetAssembly& a, bool enabled,
                                        const std::vector<int>& outlet_cells) {
  mesh_ = &mesh;
  assembly_ = &a;
  // The boundary of each component's solved region: faces between a field cell and a
  // receptor or hole (blocks of different components are never connected, so both cells of
  // a face belong to one component), oriented out of the field cell.
  fringe_faces_.clear();
  components_.clear();
  component_count_ = 0;
  if (a.component.size() != std::size_t(mesh.n_cells)) return;
  for (int k : a.component) component_count_ = std::max(component_count_, std::size_t(k) + 1);
  for (std::size_t f = 0; f < std::size_t(mesh.n_faces()); ++f) {
    const auto P = std::size_t(mesh.owner[f]), N = std::size_t(mesh.neighbour[f]);
    const bool field_P = a.type[P] == CellType::field, field_N = a.type[N] == CellType::field;
    if (field_P != field_N) fringe_faces_.push_back({int(f), a.component[P], field_P ? 1.0 : -1.0});
  }
  // Components whose fringe defect the continuity of their field cells does not already
  // fix: those with receptors and a fixed-pressure boundary (an outlet takes up the
  // defect). A closed component (a body grid: walls and its fringe) has none.
  if (!enabled) return;
  std::vector<char> has_receptor(component_count_, 0), has_outlet(component_count_, 0);
  for (int r : a.receptor) has_receptor[std::size_t(a.component[std::size_t(r)])] = 1;
  for (int c : outlet_cells) has_outlet[std::size_t(a.component[std::size_t(c)])] = 1;
  for (std::size_t k = 0; k < component_count_; ++k)
    if (has_receptor[k] && has_outlet[k]) components_.push_back(int(k));
}

void FringeMassCorrection::defect(const std::vector<double>& phi, std::vector<double>& defect,
                                  std::vector<double>& magnitude) const {
  defect.assign(component_count_, 0.0);
  magnitude.assign(component_count_, 0.0);
  for (const FringeFace& ff : fringe_faces_) {
    const double F = phi[std::size_t(ff.face)];
    defect[std::size_t(ff.component)] += ff.sign * F;
    magnitude[std::size_t(ff.component)] += std::abs(F);
  }
}

std::vector<double> FringeMassCorrection::receptor_offsets(const std::vector<double>& p) const {
  const OversetAssembly& a = *assembly_;
  std::vector<double> sum(components_.size(), 0.0), count(components_.size(), 0.0);
  for (std::size_t j = 0; j < components_.size(); ++j)
    for (std::size_t k = 0; k < a.receptor.size(); ++k) {
      const auto r = std::size_t(a.receptor[k]);
      if (a.component[r] != components_[j]) continue;
      double o = p[r];
      for (int st = a.stencil_offset[k]; st < a.stencil_offset[k + 1]; ++st)
        o -= a.stencil_weight[std::size_t(st)] * p[std::size_t(a.stencil_cell[std::size_t(st)])];
      sum[j] += o;
      count[j] += 1;
    }
  for (std::size_t j = 0; j < sum.size(); ++j) sum[j] = count[j] > 0 ? sum[j] / count[j] : 0.0;
  return sum;
}

void FringeMassCorrection::keep_offsets(const std::vector<double>& receptor_scale, const std::vector<double>& p,
                                        std::vector<double>& rhs) const {
  const OversetAssembly& a = *assembly_;
  const std::vector<double> lambda0 = receptor_offsets(p);
  for (std::size_t j = 0; j < components_.size(); ++j)
    for (std::size_t k = 0; k < a.receptor.size(); ++k)
      if (a.component[std::size_t(a.receptor[k])] == components_[j])
        rhs[std::size_t(a.receptor[k])] = receptor_scale[k] * lambda0[j];
}

LinearSolveReport FringeMassCorrection::solve(PressureSolver& solver, const CsrMatrix& A, const CsrMatrix* coarse,
                                              const std::vector<double>& receptor_scale, const Colouring& colours,
                                              const std::vector<double>& rhs, const std::vector<double>& phi_star,
                                              const std::vector<double>& face_coef, double tolerance,
                                              std::vector<double>& p, std::vector<double>& offsets) {
  // One bordered system: the pressure and, per corrected component j, an offset λ_j of its
  // receptor rows (p_r − Σ w p_d = λ_j; those rows are scaled by c_r, so the column holds
  // −c_r), with the row "component k's fringe defect vanishes":
  //   D_k(p) = Σ_faces sign (φ*_f − a_f (p_N − p_P)) = 0.
  const auto m = components_.size();
  const auto n = std::size_t(mesh_->n_cells);
  const OversetAssembly& a = *assembly_;
  PressureSolver::Border B;
  B.column.resize(m);
  B.row.resize(m);
  B.rhs.assign(m, 0.0);
  B.scale.assign(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t k = 0; k < a.receptor.size(); ++k) {
      const int r = a.receptor[k];
      if (a.component[std::size_t(r)] == components_[j]) B.column[j].emplace_back(r, -receptor_scale[k]);
    }
    for (const FringeFace& ff : fringe_faces_) {
      if (ff.component != components_[j]) continue;
      const auto f = std::size_t(ff.face);
      B.row[j].emplace_back(mesh_->owner[f], ff.sign * face_coef[f]);
      B.row[j].emplace_back(mesh_->neighbour[f], -ff.sign * face_coef[f]);
      B.rhs[j] -= ff.sign * phi_star[f];
      B.scale[j] += face_coef[f];
    }
    if (!(B.scale[j] > 0)) B.scale[j] = 1;
  }
  std::vector<double>& x = work_x_;
  x.assign(p.begin(), p.end());
  const std::vector<double> lambda0 = receptor_offsets(p);  // what the present pressure has
  x.insert(x.end(), lambda0.begin(), lambda0.end());
  const LinearSolveReport lr = solver.solve_nonsymmetric(A, coarse, rhs, x, tolerance, &B, &colours);
  std::copy(x.begin(), x.begin() + std::ptrdiff_t(n), p.begin());
  offsets.assign(component_count_, 0.0);
  for (std::size_t j = 0; j < m; ++j) offsets[std::size_t(components_[j])] = x[n + j];
  return lr;
}

}  // namespace panto::hifi
