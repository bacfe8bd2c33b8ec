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
  PANTO_CHECK(n <= 64, "NewmarkContact is meant for lumped models (at most 64 degrees of freedom)");
  const double b = s_.beta, g = s_.gamma;
  const Eigen::MatrixXd A = M_ / (b * dt_ * dt_) + C_ * (g / (b * dt_)) + K_;
  A_inv_ = A.inverse();
  u_ = Eigen::VectorXd::Zero(n);
  if (contact_dof_ >= 0) {
    u_ = A_inv_.col(contact_dof_);
    e_u_ = u_(contact_dof_);
  }
  // b = f + P q + Q v + R a with P = M/(βΔt²) + γC/(βΔt), Q = M/(βΔt) + (γ/β − 1) C,
  // R = (1/(2β) − 1) M + Δt (γ/(2β) − 1) C; premultiplied by A⁻¹ once.
  Eigen::MatrixXd PQR(n, 3 * n);
  PQR.leftCols(n) = M_ / (b * dt_ * dt_) + C_ * (g / (b * dt_));
  PQR.middleCols(n, n) = M_ / (b * dt_) + C_ * (g / b - 1);
  PQR.rightCols(n) = M_ * (0.5 / b - 1) + C_ * (dt_ * (0.5 * g / b - 1));
  G_ = A_inv_ * PQR;
  A_inv_rows_ = A_inv_;
  G_rows_ = G_;
  q_ = v_ = a_ = Eigen::VectorXd::Zero(n);
}

void NewmarkContact::initialise(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& f, double k_c, double y_c) {
  q_ = q;
  v_ = v;
  Eigen::VectorXd rhs = f - C_ * v_ - K_ * q_;
  if (contact_dof_ >= 0 && q_(contact_dof_) >= y_c) rhs(contact_dof_) -= k_c * (q_(contact_dof_) - y_c);
  a_ = M_.ldlt().solve(rhs);
}

void NewmarkContact::restore(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  PANTO_CHECK(q.size() == q_.size() && v.size() == q_.size() && a.size() == q_.size(),
              "a state of the same structure");
  q_ = q;
  v_ = v;
  a_ = a;
}

namespace {

struct StepData {
  const double* __restrict A_inv;  // n × n, row-major
  const double* __restrict G;      // n × 3n, row-major
  const double* __restrict u;      // A⁻¹ e
  const double* __restrict f;
  double* __restrict q;
  double* __restrict v;
  double* __restrict a;
  double c1, c2, c3, dt, gamma, e_u;
  int contact_dof;
};

// One step on raw arrays. N > 0 fixes the size at compile time, so that the loops of the few
// degrees of freedom of a lumped pantograph unroll; N = 0 takes the size at run time.
template <int N>
NewmarkContact::StepResult step_kernel(const StepData& d, int n_runtime, double k_c, double y_c) {
  const int n = N > 0 ? N : n_runtime;
  double qf[N > 0 ? N : 64];
  PANTO_ASSERT(n <= 64);
  for (int i = 0; i < n; ++i) {
    const double* ai = d.A_inv + i * n;
    const double* gi = d.G + i * 3 * n;
    double s = 0;
    for (int j = 0; j < n; ++j)
      s += ai[j] * d.f[j] + gi[j] * d.q[j] + gi[n + j] * d.v[j] + gi[2 * n + j] * d.a[j];
    qf[i] = s;
  }
  NewmarkContact::StepResult r;
  if (d.contact_dof >= 0) {
    const double gap = qf[d.contact_dof] - y_c;
    if (gap >= 0) {
      const double force = k_c * gap / (1 + k_c * d.e_u);
      for (int i = 0; i < n; ++i) qf[i] -= force * d.u[i];
      r.in_contact = true;
      r.contact_force_N = force;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double a_new = (qf[i] - d.q[i]) * d.c1 - d.v[i] * d.c2 - d.a[i] * d.c3;
    d.v[i] += d.dt * ((1 - d.gamma) * d.a[i] + d.gamma * a_new);
    d.a[i] = a_new;
    d.q[i] = qf[i];
  }
  return r;
}

}  // namespace

NewmarkContact::StepResult NewmarkContact::step(const Eigen::VectorXd& f_next, double k_c,
                                                double y_c) {
  // q_free = A⁻¹ b,  b = f_{n+1} + M[q/(βΔt²) + v/(βΔt) + (1/(2β) − 1)a]
  //                          + C[γq/(βΔt) + (γ/β − 1)v + Δt(γ/(2β) − 1)a]  = A⁻¹ f + G [q; v; a]
  // then the contact correction α u and the Newmark updates
  // a_{n+1} = (q_{n+1} − q_n)/(βΔt²) − v_n/(βΔt) − (1/(2β) − 1) a_n,
  // v_{n+1} = v_n + Δt[(1−γ)a_n + γ a_{n+1}].
  // Plain loops: for a handful of degrees of freedom Eigen's general matrix–vector kernel
  // costs more in set-up than in arithmetic (measured: 36 % of a step).
  const double b = s_.beta, dt = dt_;
  const StepData d{A_inv_rows_.data(), G_rows_.data(), u_.data(), f_next.data(), q_.data(),
                   v_.data(), a_.data(), 1 / (b * dt * dt), 1 / (b * dt), 0.5 / b - 1, dt,
                   s_.gamma, e_u_, contact_dof_};
  const int n = int(q_.size());
  switch (n) {
    case 1: return step_kernel<1>(d, n, k_c, y_c);
    case 2: return step_kernel<2>(d, n, k_c, y_c);
    case 3: return step_kernel<3>(d, n, k_c, y_c);
    case 4: return step_kernel<4>(d, n, k_c, y_c);
    case 5: return step_kernel<5>(d, n, k_c, y_c);
    case 6: return step_kernel<6>(d, n, k_c, y_c);
    default: return step_kernel<0>(d, n, k_c, y_c);
  }
}

double NewmarkContact::energy() const {
  return 0.5 * v_.dot(M_ * v_) + 0.5 * q_.dot(K_ * q_);
}

}  // namespace panto::pcs
