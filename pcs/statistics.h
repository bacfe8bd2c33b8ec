// Contact-force statistics in the style of EN 50317/50318 and the EN 50367 acceptance
// checks the paper applies (§4.2.3.2).
#pragma once

#include <span>
#include <vector>

#include "core/json.h"

namespace panto::pcs {

struct ForceStatistics {
  double mean_N = 0, std_N = 0, max_N = 0, min_N = 0;
  double stat_max_N = 0, stat_min_N = 0;  ///< F_m ± 3σ
  double range_N = 0;                      ///< F_max − F_min
  double loss_of_contact_percent = 0;      ///< share of the window with F_c = 0
  double longest_loss_ms = 0;
  Json to_json() const;
};

/// Statistics of a sampled contact force at a fixed step dt_s. Loss of contact is F ≤ 0.
ForceStatistics force_statistics(std::span<const double> force_N, double dt_s);

/// EN 50367 checks used in the paper: F_m = 0.00097 v² + 70 N (±10 % band here, for runs
/// that set the uplift to meet it), σ < 0.3 F_m, F_max < 350 N, contact-point amplitude
/// below 80 mm.
struct En50367Check {
  double target_mean_N = 0;
  double mean_tolerance_N = 0;  ///< the accepted band is target_mean_N ± mean_tolerance_N
  double std_limit_N = 0;       ///< 0.3 F_m of the statistics judged
  bool mean_ok = false, std_ok = false, max_ok = false, amplitude_ok = false;
  bool stat_min_positive = false;  ///< F_m − 3σ > 0: shown beside the verdict, not part of it
  bool pass() const { return mean_ok && std_ok && max_ok && amplitude_ok; }
  Json to_json() const;
};
constexpr double kEnMaxForce_N = 350.0;        // EN 50367 F_max limit
constexpr double kEnStdRatio = 0.3;            // EN 50367 σ < 0.3 F_m
constexpr double kEnMaxAmplitude_mm = 80.0;    // EN 50367 vertical amplitude limit
constexpr double kEnMeanTolerance = 0.10;      // accepted band around the target mean
/// Against the target mean 0.00097 v² + 70 at `speed_kmh`.
En50367Check en50367_check(const ForceStatistics& s, double speed_kmh, double amplitude_mm);
/// Against a given target mean (statistics.target_mean_force_N).
En50367Check en50367_check_target(const ForceStatistics& s, double target_mean_N, double amplitude_mm);

}  // namespace panto::pcs
