// Lumped-mass pantograph (paper §3.1.1, Eqs. 1–3): a vertical chain of masses, mass i joined
// to mass i−1 by spring K_i and damper c_i, mass 0 to the ground (the roof). Displacements
// are measured upwards from the working position; gravity is balanced by the static uplift.
// Valid for the vertical dynamics of a pantograph at a fixed working height; it leaves out
// the mechanism's nonlinearity (see kinematics.h for the poses) and the strip's bending.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::pcs {

struct LumpedPantograph {
  std::vector<std::string> names;          ///< bottom to top, e.g. lower_arm … contact_strip
  std::vector<double> mass_kg;             ///< m_i
  std::vector<double> stiffness_N_per_m;   ///< K_i, joins mass i to i−1 (i = 0: to ground)
  std::vector<double> damping_Ns_per_m;    ///< c_i, as K_i

  int dof() const { return int(mass_kg.size()); }
  int top() const { return dof() - 1; }  ///< the mass in contact with the wire
  Eigen::MatrixXd mass_matrix() const;
  Eigen::MatrixXd stiffness_matrix() const;
  Eigen::MatrixXd damping_matrix() const;
  /// Undamped natural frequencies of the free pantograph (no wire), Hz, ascending.
  std::vector<double> natural_frequencies_Hz() const;

  /// Undamped modes of the chain with a spring of `contact_stiffness_N_per_m` from the top
  /// mass to the ground (0: the free pantograph; the catenary's k: pressed on the wire):
  /// (K + k e eᵀ) φ = ω² M φ. Frequencies ascending; each shape (a column, bottom to top)
  /// scaled so that its largest component is +1.
  struct Modes {
    std::vector<double> frequency_Hz;
    Eigen::MatrixXd shapes;
  };
  Modes modes(double contact_stiffness_N_per_m = 0) const;

  /// Paper Table 1: 4 masses (lower arm, upper frame, pan-head, contact strip).
  static LumpedPantograph li2025_table1();
  /// Paper §4.2.3.1 after Pombo & Ambrósio 2012: 3 masses, pan-head mass 6.5–9.5 kg.
  static LumpedPantograph pombo2012(double pan_head_mass_kg = 7.5);
  /// EN 50318:2002 reference 2-mass model (frame 15 kg on 50 N/m, head 7.2 kg on 4200 N/m).
  static LumpedPantograph en50318();
  static std::vector<std::string> preset_names();
  static LumpedPantograph preset(const std::string& name);
};

}  // namespace panto::pcs
