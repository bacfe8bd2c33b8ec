// "Nice" axis ticks: steps of 1, 2 or 5 × 10^k (Heckbert, "Nice numbers for graph labels",
// Graphics Gems 1990), the step whose tick count is closest to `target_count`; the axis
// range is widened to whole steps unless asked to keep it.
#pragma once

#include <string>
#include <vector>

namespace panto::render {

struct Ticks {
  double lo = 0.0, hi = 1.0;  ///< axis range, a whole number of steps
  double step = 0.1;
  std::vector<double> values;  ///< lo, lo + step, ..., hi
};

/// Nice ticks for [lo, hi]; an empty or reversed range is widened around its value.
/// `expand_range` = false keeps [lo, hi] and returns only the ticks inside it.
Ticks nice_ticks(double lo, double hi, int target_count = 6, bool expand_range = true);

/// Decades for a logarithmic axis: lo, hi rounded out to powers of ten, one tick per decade.
Ticks log_ticks(double lo, double hi);

/// Label with just enough decimals for `step` ("0.25", "150", "1e-05").
std::string format_tick(double value, double step);

}  // namespace panto::render
