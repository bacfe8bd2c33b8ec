// Newmark-β integration of a linear structure M q'' + C q' + K q = f(t) with one unilateral
// penalty contact (paper Eq. 9) on a single degree of freedom:
//   f_contact = −e F_c,  F_c = k_c (e·q − y_c) if e·q ≥ y_c, else 0.
//
// Per step, with A = M/(β Δt²) + γ C/(β Δt) + K (constant for a fixed Δt, inverted once):
//   A q_free = b(q_n, v_n, a_n, f_{n+1})                        (no contact)
//   q_{n+1} = q_free + α u,  u = A⁻¹ e,  α = k_c (y_c − e·q_free) / (1 + k_c e·u)
// The second line is the Sherman–Morrison solution of (A + k_c e eᵀ) q = b + k_c y_c e. Since
// F_c = k_c (e·q_free − y_c)/(1 + k_c e·u) has the sign of the free gap, the contact state of
// the step is decided exactly from q_free: no iteration and no one-step lag.
//
// β = 1/4, γ = 1/2 (average acceleration) is unconditionally stable and second-order
// accurate, and conserves the energy of an undamped linear system.
#pragma once

#include <Eigen/Dense>

namespace panto::pcs {

struct NewmarkSettings {
  double beta = 0.25;   ///< Newmark β
  double gamma = 0.5;   ///< Newmark γ
};

class NewmarkContact {
 public:
  /// `contact_dof` is the degree of freedom that touches the wire (−1: no contact).
  NewmarkContact(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                 double dt_s, NewmarkSettings settings, int contact_dof);

  /// Sets the state and computes a consistent initial acceleration from the forces.
  void initialise(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& f,
                  double contact_stiffness_N_per_m, double wire_height_m);

  /// Sets the state as it was (q, v, a of an earlier step, or of a saved run): unlike
  /// `initialise`, the acceleration is taken as given, so the steps that follow repeat those
  /// of the original bit for bit.
  void restore(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a);

  struct StepResult {
    double contact_force_N = 0;
    bool in_contact = false;
  };
  /// One step to t + Δt with external forces f_{n+1} and the contact law at t + Δt.
  StepResult step(const Eigen::VectorXd& f_next, double contact_stiffness_N_per_m,
                  double wire_height_m);

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& a() const { return a_; }
  double dt() const { return dt_; }
  /// Kinetic + elastic energy ½ vᵀMv + ½ qᵀKq (contact spring excluded).
  double energy() const;

 private:
  Eigen::MatrixXd M_, C_, K_;
  double dt_;
  NewmarkSettings s_;
  int contact_dof_;
  Eigen::MatrixXd A_inv_;
  Eigen::MatrixXd G_;      // A⁻¹ [P Q R]: q_free = A⁻¹ f + G [q; v; a]
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A_inv_rows_, G_rows_;
  Eigen::VectorXd u_;      // A⁻¹ e
  double e_u_ = 0;         // e·u
  Eigen::VectorXd q_, v_, a_;
};

}  // namespace panto::pcs
