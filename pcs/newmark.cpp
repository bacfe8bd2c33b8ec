#include "pcs/newmark.h"

#include "core/error.h"

namespace panto::pcs {

NewmarkContact::NewmarkContact(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C,
                               const Eigen::MatrixXd& K, double dt_s, NewmarkSettings settings,
                               int contact_dof)
    : M_(M), C_(C), K_(K), dt_(dt_s), s_(settings), contact_dof_(contact_dof) {
  const int n = int(M.rows());
  PANTO_CHECK(M.cols() == n && C.rows() == n && K.rows() == n, "matrix sizes differ");
  PANTO_CHECK(dt_s > 0 && settings.beta > 0, "Newmark needs dt > 0 and beta > 0");
  const double b = s_.beta, g = s_.gamma;
  const Eigen::MatrixXd A = M_ / (b * dt_ * dt_) + C_ * (g / (b * dt_)) + K_;
  A_inv_ = A.inverse();
  u_ = Eigen::VectorXd::Zero(n);
  if (contact_dof_ >= 0) {
    u_ = A_inv_.col(contact_dof_);
    e_u_ = u_(contact_dof_);
  }
  q_ = v_ = a_ = b_ = q_free_ = a_next_ = Eigen::VectorXd::Zero(n);
}

void NewmarkContact::initialise(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& f, double k_c, double y_c) {
  q_ = q;
  v_ = v;
  Eigen::VectorXd rhs = f - C_ * v_ - K_ * q_;
  if (contact_dof_ >= 0 && q_(contact_dof_) >= y_c) rhs(contact_dof_) -= k_c * (q_(contact_dof_) - y_c);
  a_ = M_.ldlt().solve(rhs);
}

NewmarkContact::StepResult NewmarkContact::step(const Eigen::VectorXd& f_next, double k_c,
                                                double y_c) {
  const double b = s_.beta, g = s_.gamma, dt = dt_;
  // b = f_{n+1} + M[q/(βΔt²) + v/(βΔt) + (1/(2β) − 1)a] + C[γq/(βΔt) + (γ/β − 1)v + Δt(γ/(2β) − 1)a]
  a_next_.noalias() = q_ / (b * dt * dt) + v_ / (b * dt) + a_ * (0.5 / b - 1);
  b_.noalias() = f_next + M_ * a_next_;
  a_next_.noalias() = q_ * (g / (b * dt)) + v_ * (g / b - 1) + a_ * (dt * (0.5 * g / b - 1));
  b_.noalias() += C_ * a_next_;
  q_free_.noalias() = A_inv_ * b_;

  StepResult r;
  if (contact_dof_ >= 0) {
    const double gap = q_free_(contact_dof_) - y_c;
    if (gap >= 0) {
      const double alpha = -k_c * gap / (1 + k_c * e_u_);
      q_free_.noalias() += alpha * u_;
      r.in_contact = true;
      r.contact_force_N = k_c * gap / (1 + k_c * e_u_);
    }
  }
  // a_{n+1} = (q_{n+1} − q_n)/(βΔt²) − v_n/(βΔt) − (1/(2β) − 1) a_n ;  v_{n+1} = v_n + Δt[(1−γ)a_n + γ a_{n+1}]
  a_next_.noalias() = (q_free_ - q_) / (b * dt * dt) - v_ / (b * dt) - a_ * (0.5 / b - 1);
  v_.noalias() += dt * ((1 - g) * a_ + g * a_next_);
  a_.swap(a_next_);
  q_.swap(q_free_);
  return r;
}

double NewmarkContact::energy() const {
  return 0.5 * v_.dot(M_ * v_) + 0.5 * q_.dot(K_ * q_);
}

}  // namespace panto::pcs
