// The one result schema of a pantograph–catenary run (docs/summary_keys.md): the contact-force
// statistics raw and low-passed, the EN 50367 checks, the contact point's uplift and amplitude,
// the dominant frequencies and the per-mass figures, computed by one piece of code from the
// histories over the evaluation window, whatever loaded the pantograph — a pcs run (no aero,
// a table, the surrogate) or a hifi-coupled run. EN 50367 is judged on the low-passed force,
// as EN 50317/50318 evaluate contact forces (0–20 Hz), with the raw verdict beside it.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/json.h"
#include "pcs/pcs_case.h"
#include "pcs/statistics.h"

namespace panto::pcs {

/// Histories over the evaluation window at a fixed sample step.
struct ContactRecord {
  double dt_s = 0;
  std::vector<double> time_s, contact_force_N, contact_point_height_m;
  /// The 0–lowpass_Hz force over the window, filtered over the whole run so that the filter's
  /// start-up edge falls before the window.
  std::vector<double> contact_force_filtered_N;
  std::vector<std::string> mass_names;          ///< bottom to top, as the preset names them
  std::vector<std::vector<double>> x_m, a_mps2, aero_N;  ///< [mass][sample]
  /// Lower-arm angle every `kinematics_stride`-th sample (may be empty: no frequency then).
  std::vector<double> lower_arm_angle_deg;
  int kinematics_stride = 1;
};

/// What the statistics need of the case: the speed (the EN target), the filter and the bands.
struct ContactSettings {
  double speed_kmh = 0;
  double target_mean_N = 0;  ///< the EN 50367 target mean; 0: 0.00097 v² + 70 at speed_kmh
  double lowpass_Hz = 20;
  double force_band_Hz[2] = {0.5, 50};
  double contact_point_band_Hz[2] = {0.5, 20};
  double lower_arm_band_Hz[2] = {0.1, 5};
  double uplift_N = 0;  ///< the static uplift in effect
  static ContactSettings of(const PcsCase& c, double uplift_N);
};

struct MassStatistics {
  double x_mean_m = 0, x_std_m = 0;          ///< displacement from the working position
  double a_max_mps2 = 0, a_min_mps2 = 0;
  double aero_mean_N = 0, aero_std_N = 0;    ///< aerodynamic load on the mass
};

/// The contact force's statistics and the EN 50367 checks: what a design evaluation needs
/// (pcs::evaluate), and the first part of every run's statistics.
struct ContactForceStatistics {
  ForceStatistics raw, filtered;
  En50367Check en;      ///< judged on the filtered force
  En50367Check en_raw;  ///< the same on the raw force
  double lowpass_Hz = 20, uplift_N = 0;
  double uplift_max_mm = 0, amplitude_mm = 0, peak_to_peak_mm = 0;
};

/// From the raw and the low-passed force over the evaluation window and the extremes of the
/// contact point's height there (m).
ContactForceStatistics contact_force_statistics(std::span<const double> force_N,
                                                std::span<const double> force_filtered_N,
                                                double contact_point_min_m, double contact_point_max_m,
                                                double dt_s, const ContactSettings& s);

struct ContactStatistics : ContactForceStatistics {
  double f_contact_force_Hz = 0, f_contact_point_Hz = 0, f_lower_arm_Hz = 0;
  std::vector<std::string> mass_names;
  std::vector<MassStatistics> masses;
  /// The aerodynamic load of the whole pantograph, Σ over the masses per sample (as a CFD
  /// run's lift of all its parts is): mean and σ.
  double aero_total_mean_N = 0, aero_total_std_N = 0;
  /// Writes contact_force, contact_force_filtered, uplift, contact_point, en50367,
  /// frequencies, masses, accelerations and aero (the whole pantograph's load) into `j`.
  void write_json(Json& j) const;
};

/// The 0–lowpass_Hz contact force of a record sampled every dt_s (4th-order Butterworth, zero
/// phase); a record sampled at 2·lowpass_Hz or less holds nothing above the cut-off and is
/// returned as it is.
std::vector<double> lowpass_contact_force(const std::vector<double>& force_N, double dt_s, double lowpass_Hz);

/// Needs at least 16 samples; the spectra are taken on a decimated copy (≥ 10 samples per
/// period of each band's top frequency).
ContactStatistics contact_statistics(const ContactRecord& r, const ContactSettings& s);

/// The top-level keys that write_json writes (the schema every run kind shares).
const std::vector<std::string>& contact_summary_keys();

}  // namespace panto::pcs
