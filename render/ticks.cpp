#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace panto::render {

namespace {
double nice_number(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice;
  if (round)
    nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  else
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  return nice * std::pow(10.0, exponent);
}
}  // namespace

Ticks nice_ticks(double lo, double hi, int target_count, bool expand_range) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  target_count = std::max(2, target_count);
  const double range = nice_number(hi - lo, false);
  const double step = nice_number(range / (target_count - 1), true);
  Ticks t;
  t.step = step;
  const double eps = 1e-9 * step;
  if (expand_range) {
    t.lo = std::floor(lo / step + 1e-9) * step;
    t.hi = std::ceil(hi / step - 1e-9) * step;
  } else {
    t.lo = lo;
    t.hi = hi;
  }
  for (double v = std::ceil((t.lo - eps) / step) * step; v <= t.hi + eps; v += step)
    t.values.push_back(std::abs(v) < eps ? 0.0 : v);
  return t;
}

Ticks log_ticks(double lo, double hi) {
  lo = std::max(lo, 1e-300);
  hi = std::max(hi, lo * 10);
  Ticks t;
  const double e0 = std::floor(std::log10(lo) + 1e-9);
  const double e1 = std::ceil(std::log10(hi) - 1e-9);
  t.lo = std::pow(10.0, e0);
  t.hi = std::pow(10.0, std::max(e1, e0 + 1));
  t.step = 10.0;
  for (double e = e0; e <= std::max(e1, e0 + 1) + 1e-9; e += 1) t.values.push_back(std::pow(10.0, e));
  return t;
}

std::string format_tick(double value, double step) {
  char buf[32];
  const double a = std::abs(value);
  if (a != 0.0 && (a >= 1e6 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
    return buf;
  }
  const int decimals = step >= 1.0 ? 0 : std::min(6, int(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

}  // namespace panto::render
