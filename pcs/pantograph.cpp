#include "pcs/pantograph.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "core/units.h"

namespace panto::pcs {

Eigen::MatrixXd LumpedPantograph::mass_matrix() const {
  return Eigen::Map<const Eigen::VectorXd>(mass_kg.data(), dof()).asDiagonal();
}

namespace {
// Tridiagonal assembly of a chain of two-node elements, element i between i−1 and i.
Eigen::MatrixXd chain_matrix(const std::vector<double>& k) {
  const int n = int(k.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    m(i, i) += k[i];
    if (i > 0) {
      m(i - 1, i - 1) += k[i];
      m(i, i - 1) -= k[i];
      m(i - 1, i) -= k[i];
    }
  }
  return m;
}
}  // namespace

Eigen::MatrixXd LumpedPantograph::stiffness_matrix() const { return chain_matrix(stiffness_N_per_m); }
Eigen::MatrixXd LumpedPantograph::damping_matrix() const { return chain_matrix(damping_Ns_per_m); }

std::vector<double> LumpedPantograph::natural_frequencies_Hz() const {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(stiffness_matrix(), mass_matrix());
  std::vector<double> f;
  for (int i = 0; i < dof(); ++i) f.push_back(std::sqrt(std::max(0.0, es.eigenvalues()(i))) / (2 * kPi));
  return f;
}

LumpedPantograph::Modes LumpedPantograph::modes(double contact_stiffness_N_per_m) const {
  Eigen::MatrixXd K = stiffness_matrix();
  K(top(), top()) += contact_stiffness_N_per_m;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, mass_matrix());
  Modes m;
  m.shapes = es.eigenvectors();
  for (int i = 0; i < dof(); ++i) {
    m.frequency_Hz.push_back(std::sqrt(std::max(0.0, es.eigenvalues()(i))) / (2 * kPi));
    Eigen::Index at = 0;
    m.shapes.col(i).cwiseAbs().maxCoeff(&at);
    m.shapes.col(i) /= m.shapes(at, i);
  }
  return m;
}

LumpedPantograph LumpedPantograph::li2025_table1() {
  // Paper Table 1 (Li et al., masses kg, springs N/m, dampers N·s/m).
  return {{"lower_arm", "upper_frame", "pan_head", "contact_strip"},
          {11.413, 5.475, 3.728, 1.550},
          {130, 60000, 8400, 8200},
          {300, 0, 48, 200}};
}

LumpedPantograph LumpedPantograph::pombo2012(double pan_head_mass_kg) {
  // Paper §4.2.3.1: m1 = 4.80, m2 = 4.63 kg; K = 1, 5400, 6045 N/m; C = 32, 5, 10 N·s/m.
  return {{"lower_frame", "upper_frame", "pan_head"},
          {4.80, 4.63, pan_head_mass_kg},
          {1, 5400, 6045},
          {32, 5, 10}};
}

LumpedPantograph LumpedPantograph::en50318() {
  // EN 50318:2002 reference model: m1 = 7.2 kg (head), k1 = 4200, c1 = 10;
  // m2 = 15 kg (frame), k2 = 50, c2 = 90. Listed bottom to top here.
  return {{"frame", "pan_head"}, {15.0, 7.2}, {50, 4200}, {90, 10}};
}

std::vector<std::string> LumpedPantograph::preset_names() {
  return {"li2025_table1", "pombo2012", "en50318", "custom"};
}

LumpedPantograph LumpedPantograph::preset(const std::string& name) {
  if (name == "li2025_table1") return li2025_table1();
  if (name == "pombo2012") return pombo2012();
  if (name == "en50318") return en50318();
  throw InputError("pantograph.preset", "\"" + name + "\"",
                   "expected \"li2025_table1\", \"pombo2012\", \"en50318\" or \"custom\"");
}

}  // namespace panto::pcs
