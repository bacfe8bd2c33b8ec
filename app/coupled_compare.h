// Two pantograph-coupled runs of one set-up side by side (`panto compare`): e.g. the
// surrogate-coupled pcs run against the hifi-coupled run it stands in for. Each run's
// contact-force and contact-strip histories (timeseries/pcs.csv of a pcs run,
// timeseries/pantograph.csv of a hifi run with motion "pantograph") are cut to one window of
// time since the release (a hifi run's clock starts at its hold: its motion.start_s is taken
// off), and compared statistic by statistic:
//   contact-force mean: |Δ| ≤ 2 % of the reference's;
//   contact-force σ and strip-displacement σ: |Δ| ≤ max(10 % of the reference's, the
//   reference's own half-to-half spread |s(first half) − s(second half)|).
// The reference is the first run. A window either run does not cover is an InputError.
#pragma once

#include <filesystem>
#include <string>

#include "core/json.h"

namespace panto::app {

struct CoupledCompareSettings {
  double from_s = 0;     ///< window start, s after the release
  double to_s = 1e300;   ///< window end (clipped to what both runs cover)
  double mean_tolerance = 0.02;
  double sigma_tolerance = 0.10;
};

/// The comparison as JSON (stable keys: window_s, reference, candidate, statistics.{
/// contact_force_mean_N, contact_force_std_N, strip_displacement_std_mm}.{reference,
/// candidate, error, tolerance, half_spread, pass}, pass) and a table for the terminal in
/// "table".
Json compare_coupled_runs(const std::filesystem::path& reference, const std::filesystem::path& candidate,
                          const CoupledCompareSettings& s);

}  // namespace panto::app
