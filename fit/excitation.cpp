#include "fit/excitation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/error.h"

namespace panto::fit {

namespace {

constexpr double kPi = std::numbers::pi;

// The ramp w(s) and its rate for s = t − t₀.
void ramp(double s, double ramp_s, double& w, double& dw) {
  if (s <= 0) {
    w = dw = 0;
  } else if (s < ramp_s) {
    w = 0.5 * (1 - std::cos(kPi * s / ramp_s));
    dw = 0.5 * kPi / ramp_s * std::sin(kPi * s / ramp_s);
  } else {
    w = 1;
    dw = 0;
  }
}

}  // namespace

Multisine Multisine::schroeder(double period_s, std::vector<int> harmonics, double amplitude, double start_s,
                               double ramp_s, const std::string& what) {
  if (!(period_s > 0)) throw InputError(what + ".period_s", format_value(period_s), "must be > 0");
  if (!(ramp_s >= 0)) throw InputError(what + ".ramp_s", format_value(ramp_s), "must be >= 0");
  if (!(amplitude > 0)) throw InputError(what + ".amplitude", format_value(amplitude), "must be > 0");
  if (harmonics.empty()) throw InputError(what + ".harmonics", "[]", "at least one line");
  std::vector<int> sorted = harmonics;
  std::sort(sorted.begin(), sorted.end());
  if (sorted.front() <= 0 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw InputError(what + ".harmonics", "[...]", "distinct whole numbers > 0");
  Multisine m;
  m.period_s = period_s;
  m.harmonics = std::move(harmonics);
  const int K = int(m.harmonics.size());
  m.amplitude.assign(std::size_t(K), amplitude);
  for (int k = 1; k <= K; ++k) m.phase_rad.push_back(-kPi * k * (k - 1) / K);
  m.start_s = start_s;
  m.ramp_s = ramp_s;
  return m;
}

double Multisine::value(double t) const {
  const double s = t - start_s;
  if (s <= 0) return 0.0;
  double w, dw;
  ramp(s, ramp_s, w, dw);
  double y = 0;
  for (std::size_t k = 0; k < harmonics.size(); ++k)
    y += amplitude[k] * std::sin(2 * kPi * harmonics[k] / period_s * s + phase_rad[k]);
  return w * y;
}

double Multisine::rate(double t) const {
  const double s = t - start_s;
  if (s <= 0) return 0.0;
  double w, dw;
  ramp(s, ramp_s, w, dw);
  double y = 0, v = 0;
  for (std::size_t k = 0; k < harmonics.size(); ++k) {
    const double om = 2 * kPi * harmonics[k] / period_s, th = om * s + phase_rad[k];
    y += amplitude[k] * std::sin(th);
    v += amplitude[k] * om * std::cos(th);
  }
  return dw * y + w * v;
}

std::vector<double> Multisine::frequencies_Hz() const {
  std::vector<double> f;
  for (int n : harmonics) f.push_back(n / period_s);
  return f;
}

CsvTable motion_table(const std::vector<Multisine>& parts, double step_s, double end_s) {
  PANTO_CHECK(step_s > 0 && end_s > 0, "a positive table step and end");
  const long n = std::lround(end_s / step_s);
  std::vector<double> t, y, v;
  for (long k = 0; k <= n; ++k) {
    const double tk = double(k) * step_s;
    double yk = 0, vk = 0;
    for (const Multisine& p : parts) {
      yk += p.value(tk);
      vk += p.rate(tk);
    }
    t.push_back(tk);
    y.push_back(yk);
    v.push_back(vk);
  }
  CsvTable table;
  table.add_column("time_s", t);
  table.add_column("y_m", y);
  table.add_column("v_mps", v);
  return table;
}

bool disjoint_lines(const Multisine& a, const Multisine& b) {
  for (double fa : a.frequencies_Hz())
    for (double fb : b.frequencies_Hz())
      if (std::abs(fa - fb) <= 1e-9 * std::max(fa, fb)) return false;
  return true;
}

}  // namespace panto::fit
