#include "fit/periodic.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/config.h"
#include "core/error.h"

namespace panto::fit {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}

double PeriodicPart::value(double t_s) const {
  const double th = kTwoPi * (t_s - start_s) / period_s;
  double y = coefficients(0).real();
  for (int n = 1; n <= harmonics(); ++n) {
    const std::complex<double> c = coefficients(n);
    y += c.real() * std::cos(n * th) - c.imag() * std::sin(n * th);
  }
  return y;
}

Eigen::VectorXd PeriodicPart::series(Eigen::Index samples, double sample_time_s) const {
  Eigen::VectorXd y(samples);
  for (Eigen::Index k = 0; k < samples; ++k) y(k) = value(double(k) * sample_time_s);
  return y;
}

PeriodicPart periodic_part(const Eigen::VectorXd& y, double Ts, double period_s, double start_s, double band_Hz,
                           const std::string& what) {
  if (!(period_s > 0)) throw InputError(what + ".period_s", format_value(period_s), "must be > 0");
  if (!(band_Hz > 0)) throw InputError(what + ".band_Hz", format_value(band_Hz), "must be > 0");
  const int K = int(std::floor(band_Hz * period_s + 1e-9));
  const double per_period = period_s / Ts;
  if (per_period < 2.0 * (2 * K + 1))
    throw InputError(what + ".band_Hz", format_value(band_Hz),
                     "a band whose harmonics a period resolves (" + format_value(per_period) + " samples per period)");
  const Eigen::Index first = Eigen::Index(std::ceil(start_s / Ts - 1e-9));
  const int P = int(std::floor((double(y.size() - first) * Ts + 1e-9 * Ts) / period_s));
  if (first < 0 || P < 1)
    throw InputError(what + ".period_s", format_value(period_s),
                     "a record holding a whole period from " + format_value(start_s) + " s (it has " +
                         format_value(double(y.size()) * Ts) + " s)");
  PeriodicPart part;
  part.period_s = period_s;
  part.start_s = start_s;
  part.periods = P;
  Eigen::MatrixXcd c(P, K + 1);
  for (int p = 0; p < P; ++p) {
    // the samples with t₀ + pT ≤ t < t₀ + (p + 1)T
    std::vector<Eigen::Index> rows;
    for (Eigen::Index k = first; k < y.size(); ++k) {
      const double s = (double(k) * Ts - start_s) / period_s - p;
      if (s >= -1e-9 && s < 1 - 1e-9) rows.push_back(k);
    }
    Eigen::MatrixXd A(Eigen::Index(rows.size()), 2 * K + 1);
    Eigen::VectorXd b(Eigen::Index(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const double th = kTwoPi * (double(rows[r]) * Ts - start_s) / period_s;
      A(Eigen::Index(r), 0) = 1;
      for (int n = 1; n <= K; ++n) {
        A(Eigen::Index(r), 2 * n - 1) = std::cos(n * th);
        A(Eigen::Index(r), 2 * n) = -std::sin(n * th);
      }
      b(Eigen::Index(r)) = y(rows[r]);
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    c(p, 0) = x(0);
    for (int n = 1; n <= K; ++n) c(p, n) = {x(2 * n - 1), x(2 * n)};
  }
  part.coefficients = c.colwise().mean().transpose();
  part.standard_errors = Eigen::VectorXd::Constant(K + 1, std::numeric_limits<double>::quiet_NaN());
  if (P > 1)
    for (int n = 0; n <= K; ++n)
      part.standard_errors(n) = std::sqrt((c.col(n).array() - part.coefficients(n)).abs2().sum() / (2.0 * P * (P - 1)));
  return part;
}

std::vector<int> excited_lines(const PeriodicPart& input, double fraction) {
  double largest = 0;
  for (int n = 1; n <= input.harmonics(); ++n) largest = std::max(largest, std::abs(input.coefficients(n)));
  std::vector<int> lines;
  for (int n = 1; n <= input.harmonics(); ++n)
    if (largest > 0 && std::abs(input.coefficients(n)) >= fraction * largest) lines.push_back(n);
  return lines;
}

}  // namespace panto::fit
