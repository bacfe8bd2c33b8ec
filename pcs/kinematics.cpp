#include "pcs/kinematics.h"

#include <cmath>

#include "core/error.h"

namespace panto::pcs {

FourBarGeometry FourBarGeometry::reference() {
  FourBarGeometry g;
  // Working pose: δ = 20°, F at 1.36 m (strip top at 1.58 m): sin β = (1.36 − D_y)/DF.
  const Eigen::Vector2d D = g.A_m + g.AD_m * Eigen::Vector2d(std::cos(g.working_delta_rad),
                                                             std::sin(g.working_delta_rad));
  const double beta = std::asin((1.36 - D.y()) / g.DF_m);
  const Eigen::Vector2d C = D + g.DC_m * Eigen::Vector2d(std::cos(beta), -std::sin(beta));
  g.BC_m = (C - g.B_m).norm();
  return g;
}

FourBarKinematics::FourBarKinematics(FourBarGeometry g) : g_(std::move(g)) {
  if (g_.BC_m <= 0) {
    FourBarGeometry r = FourBarGeometry::reference();
    g_.BC_m = r.BC_m;
  }
  // Working pose: δ given, β from the closure |C − B| = BC by scalar Newton.
  double beta = 0.3;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d r = residual(g_.working_delta_rad, beta, 0.0);
    const Eigen::Matrix2d J = jacobian(g_.working_delta_rad, beta);
    const double step = r(0) / J(0, 1);
    beta -= step;
    if (std::abs(step) < 1e-15) break;
  }
  working_ = evaluate(g_.working_delta_rad, beta);
  working_.residual = std::abs(residual(g_.working_delta_rad, beta, 0)(0));
  working_.converged = working_.residual < 1e-12;
  PANTO_CHECK(working_.converged, "four-bar working pose does not close");
}

FourBarPose FourBarKinematics::evaluate(double delta, double beta) const {
  FourBarPose p;
  p.delta_rad = delta;
  p.beta_rad = beta;
  p.D_m = g_.A_m + g_.AD_m * Eigen::Vector2d(std::cos(delta), std::sin(delta));
  p.F_m = p.D_m + g_.DF_m * Eigen::Vector2d(-std::cos(beta), std::sin(beta));
  p.C_m = p.D_m + g_.DC_m * Eigen::Vector2d(std::cos(beta), -std::sin(beta));
  return p;
}

FourBarKinematics::Linearisation FourBarKinematics::linearise(double delta, double beta, double target_Fy) const {
  Linearisation l;
  const FourBarPose& p = l.pose = evaluate(delta, beta);
  l.residual = {(p.C_m - g_.B_m).squaredNorm() - g_.BC_m * g_.BC_m, p.F_m.y() - target_Fy};
  const Eigen::Vector2d dD = g_.AD_m * Eigen::Vector2d(-std::sin(delta), std::cos(delta));
  const Eigen::Vector2d dC_dbeta = g_.DC_m * Eigen::Vector2d(-std::sin(beta), -std::cos(beta));
  const Eigen::Vector2d CB = p.C_m - g_.B_m;
  Eigen::Matrix2d& J = l.jacobian;
  J(0, 0) = 2 * CB.dot(dD);
  J(0, 1) = 2 * CB.dot(dC_dbeta);
  J(1, 0) = dD.y();
  J(1, 1) = g_.DF_m * std::cos(beta);
  return l;
}

Eigen::Vector2d FourBarKinematics::residual(double delta, double beta, double target_Fy) const {
  return linearise(delta, beta, target_Fy).residual;
}

Eigen::Matrix2d FourBarKinematics::jacobian(double delta, double beta) const {
  return linearise(delta, beta, 0.0).jacobian;
}

FourBarPose FourBarKinematics::solve(double dy_m, const FourBarPose* guess) const {
  // Each iterate's pose, residual and Jacobian come from one evaluation (they share the
  // angles' sines and cosines, most of the cost of a solve).
  const double target = working_.F_m.y() + dy_m;
  double delta = guess ? guess->delta_rad : working_.delta_rad;
  double beta = guess ? guess->beta_rad : working_.beta_rad;
  Linearisation l = linearise(delta, beta, target);
  int it = 0;
  for (; it < 30 && l.residual.norm() > 1e-13; ++it) {
    const Eigen::Vector2d step = l.jacobian.partialPivLu().solve(l.residual);
    delta -= step(0);
    beta -= step(1);
    l = linearise(delta, beta, target);
  }
  FourBarPose& p = l.pose;
  p.residual = l.residual.norm();
  p.iterations = it;
  p.converged = p.residual <= 1e-10;
  return p;
}

}  // namespace panto::pcs
