// Units and physical constants. SI inside panto; km/h only at the config surface.
#pragma once

namespace panto {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity_mps2 = 9.80665;  // standard gravity, ISO 80000-3

constexpr double kmh_to_mps(double speed_kmh) { return speed_kmh / 3.6; }
constexpr double mps_to_kmh(double speed_mps) { return speed_mps * 3.6; }

/// EN 50367 target mean contact force for AC lines, F_m = 0.00097 v^2 + 70 N (v in km/h);
/// used by the paper, §4.2.3.1.
constexpr double kMeanForceA_N_per_kmh2 = 0.00097;  // EN 50367, N/(km/h)^2
constexpr double kMeanForceB_N = 70.0;              // EN 50367, N
constexpr double en50367_target_mean_force_N(double speed_kmh) {
  return kMeanForceA_N_per_kmh2 * speed_kmh * speed_kmh + kMeanForceB_N;
}

}  // namespace panto
