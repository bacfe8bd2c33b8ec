// Proper orthogonal decomposition of a set of field snapshots (Sirovich 1987, "Turbulence
// and the dynamics of coherent structures"; Holmes, Lumley & Berkooz, "Turbulence, Coherent
// Structures, Dynamical Systems and Symmetry", 2nd ed. 2012, ch. 3) in the area-weighted
// inner product ⟨f, g⟩ = Σ_p w_p f_p g_p, w_p the cell area (m²) of point p:
//   x_j(p) = x̄(p) + Σ_i a_i(t_j) φ_i(p),   ⟨φ_i, φ_k⟩ = δ_ik,   (1/m) Σ_j a_i(t_j) a_k(t_j) = λ_i δ_ik,
// with λ_1 ≥ λ_2 ≥ … the energies (mean square of each mode's coefficient, unit²·m²) and
// Σ λ_i the fluctuating energy (1/m) Σ_j ‖x_j − x̄‖²_w.
//
// Computed as the thin SVD of W^{1/2} (X − x̄) (Eigen's BDCSVD; the same modes as the method of
// snapshots without squaring the condition number). Points that are masked (inside a body,
// outside every grid) are left out of the inner product; the modes and the mean are 0 there
// and so is every reconstruction's fluctuation. A snapshot set holds at most m − 1 modes of
// non-zero energy (the mean is removed). Valid for snapshots on one fixed set of points; a
// moving body's points need the snapshots in the body frame or a mask that covers its sweep.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

class Pod {
 public:
  Pod() = default;
  /// The parts as they were computed or read from a model file (sizes checked).
  Pod(Eigen::VectorXd mean, Eigen::MatrixXd modes, Eigen::VectorXd energies, Eigen::VectorXd weights,
      double fluctuating_energy);

  /// snapshots: points × m. area_m2: one weight per point (> 0 where not excluded).
  /// excluded: empty, or one flag per point (true: left out). Keeps at most `max_modes` modes
  /// (−1: every mode of non-zero energy). Throws InputError for mismatched sizes, m < 2, a
  /// negative or non-finite weight, or no point left.
  static Pod compute(const Eigen::MatrixXd& snapshots, const Eigen::VectorXd& area_m2,
                     const std::vector<bool>& excluded = {}, int max_modes = -1);

  Eigen::Index points() const { return mean_.size(); }
  int modes_kept() const { return int(modes_.cols()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  /// points × modes, w-orthonormal; each mode's largest-magnitude entry is positive.
  const Eigen::MatrixXd& modes() const { return modes_; }
  const Eigen::VectorXd& energies() const { return energies_; }
  /// The weight of each point in the inner product (0: excluded).
  const Eigen::VectorXd& weights() const { return weights_; }
  /// Σ λ_i over all modes, the kept and the dropped.
  double fluctuating_energy() const { return fluctuating_energy_; }
  /// Σ_{i≤r} λ_i / Σ λ_i for r = 1..modes_kept().
  Eigen::VectorXd cumulative_energy_fraction() const;
  /// The fewest modes whose energy is at least `fraction` (e.g. 0.9, 0.99) of the
  /// fluctuating energy; −1 when the kept modes hold less.
  int modes_for_energy_fraction(double fraction) const;

  /// a_i = ⟨φ_i, x − x̄⟩ for the first r modes (r = −1: all kept).
  Eigen::VectorXd project(const Eigen::VectorXd& field, int r = -1) const;
  /// x̄ + Σ_i a_i φ_i with as many modes as `coefficients` has.
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& coefficients) const;

 private:
  Eigen::VectorXd mean_, energies_, weights_;
  Eigen::MatrixXd modes_;
  double fluctuating_energy_ = 0;
};

}  // namespace panto::rom
