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
  // Heckbert's step, then its 1-2-5 neighbours: keep the one whose tick count is closest
  // to the target (the larger step on a tie).
  const double base = nice_number(nice_number(hi - lo, false) / (target_count - 1), true);
  auto count = [&](double step) {
    const double eps = 1e-9;
    return expand_range ? std::ceil(hi / step - eps) - std::floor(lo / step + eps) + 1
                        : std::floor(hi / step + eps) - std::ceil(lo / step - eps) + 1;
  };
  double step = base;
  for (double candidate : {base / 5, base / 2.5, base / 2, base, base * 2, base * 2.5, base * 5}) {
    const double mantissa = candidate / std::pow(10.0, std::floor(std::log10(candidate) + 1e-9));
    if (std::abs(mantissa - 1) > 1e-6 && std::abs(mantissa - 2) > 1e-6 && std::abs(mantissa - 5) > 1e-6) continue;
    const double d = std::abs(count(candidate) - target_count), d_best = std::abs(count(step) - target_count);
    if (d < d_best || (d == d_best && candidate > step)) step = candidate;
  }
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
  const double first = std::ceil((t.lo - eps) / step);
  for (double k = first; k * step <= t.hi + eps; k += 1) {
    const double v = k * step;
    t.values.push_back(std::abs(v) < eps ? 0.0 : v);
  }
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
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.0"
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

}  // namespace panto::render
