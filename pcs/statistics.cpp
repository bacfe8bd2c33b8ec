#include "pcs/statistics.h"

#include <algorithm>
#include <cmath>

#include "core/signal.h"
#include "core/units.h"

namespace panto::pcs {

ForceStatistics force_statistics(std::span<const double> f, double dt_s) {
  ForceStatistics s;
  if (f.empty()) return s;
  s.mean_N = mean(f);
  s.std_N = std_dev(f, s.mean_N);
  s.max_N = *std::ranges::max_element(f);
  s.min_N = *std::ranges::min_element(f);
  s.stat_max_N = s.mean_N + 3 * s.std_N;
  s.stat_min_N = s.mean_N - 3 * s.std_N;
  s.range_N = s.max_N - s.min_N;
  std::size_t lost = 0, run = 0, longest = 0;
  for (double v : f) {
    if (v <= 0) {
      ++lost;
      longest = std::max(longest, ++run);
    } else {
      run = 0;
    }
  }
  s.loss_of_contact_percent = 100.0 * double(lost) / double(f.size());
  s.longest_loss_ms = 1000.0 * double(longest) * dt_s;
  return s;
}

Json ForceStatistics::to_json() const {
  return Json{{"mean_N", mean_N},
              {"std_N", std_N},
              {"max_N", max_N},
              {"min_N", min_N},
              {"stat_max_N", stat_max_N},
              {"stat_min_N", stat_min_N},
              {"range_N", range_N},
              {"loss_of_contact_percent", loss_of_contact_percent},
              {"longest_loss_ms", longest_loss_ms}};
}

En50367Check en50367_check(const ForceStatistics& s, double speed_kmh, double amplitude_mm) {
  return en50367_check_target(s, en50367_target_mean_force_N(speed_kmh), amplitude_mm);
}

En50367Check en50367_check_target(const ForceStatistics& s, double target_mean_N, double amplitude_mm) {
  En50367Check c;
  c.target_mean_N = target_mean_N;
  c.mean_tolerance_N = kEnMeanTolerance * target_mean_N;
  c.std_limit_N = kEnStdRatio * s.mean_N;
  c.mean_ok = std::abs(s.mean_N - c.target_mean_N) <= c.mean_tolerance_N;
  c.std_ok = s.std_N < c.std_limit_N;
  c.max_ok = s.max_N < kEnMaxForce_N;
  c.amplitude_ok = amplitude_mm < kEnMaxAmplitude_mm;
  c.stat_min_positive = s.stat_min_N > 0;
  return c;
}

Json En50367Check::to_json() const {
  return Json{{"target_mean_N", target_mean_N},
              {"mean_tolerance_N", mean_tolerance_N},
              {"std_limit_N", std_limit_N},
              {"max_limit_N", kEnMaxForce_N},
              {"amplitude_limit_mm", kEnMaxAmplitude_mm},
              {"mean_ok", mean_ok},
              {"std_ok", std_ok},
              {"max_ok", max_ok},
              {"amplitude_ok", amplitude_ok},
              {"stat_min_positive", stat_min_positive},
              {"pass", pass()}};
}

}  // namespace panto::pcs
