#include "rom/ar_noise.h"

#include <algorithm>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/binary_io.h"
#include "core/config.h"
#include "core/error.h"
#include "rom/reflection.h"

namespace panto::rom {

double standard_normal(std::mt19937_64& engine) {
  constexpr double kTwoPow53 = 9007199254740992.0;
  const double u1 = (double(engine() >> 11) + 1.0) / kTwoPow53;  // (0, 1]: log(u1) is finite
  const double u2 = double(engine() >> 11) / kTwoPow53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

ArNoise::ArNoise(Eigen::VectorXd phi, double innovation_variance, const std::string& field)
    : phi_(std::move(phi)), innovation_variance_(innovation_variance) {
  if (!(innovation_variance_ >= 0))
    throw InputError(field + ".innovation_variance", format_value(innovation_variance_), "must be >= 0");
  kappa_ = reflection_from_polynomial(-phi_);
  for (Eigen::Index m = 0; m < kappa_.size(); ++m)
    if (!(std::abs(kappa_(m)) < 1.0))
      throw InputError(field + ".coefficients", "an AR(" + std::to_string(phi_.size()) + ") polynomial",
                       "must be stationary (reflection coefficient " + std::to_string(m + 1) + " has |k| >= 1)");
}

ArNoise ArNoise::fit_burg(const std::vector<Eigen::VectorXd>& segments, int order) {
  PANTO_CHECK(order >= 0, "AR order >= 0");
  std::vector<Eigen::VectorXd> f, b;
  double energy = 0;
  long samples = 0;
  for (const auto& s : segments) {
    if (s.size() <= order) continue;  // too short to hold one lag of this order
    const Eigen::VectorXd x = s.array() - s.mean();
    f.push_back(x);
    b.push_back(x);
    energy += x.squaredNorm();
    samples += long(x.size());
  }
  if (samples <= order)
    throw InputError("noise.order", std::to_string(order),
                     "the residual holds " + std::to_string(samples) + " usable samples: expected more than the order");
  double E = energy / double(samples);
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(order), kappa(order);
  for (int m = 1; m <= order; ++m) {
    // κ_m = −2 Σ f_n b_{n−1} / Σ (f_n² + b_{n−1}²) over n = m..N−1 of every segment.
    double num = 0, den = 0;
    for (std::size_t s = 0; s < f.size(); ++s)
      for (Eigen::Index n = m; n < f[s].size(); ++n) {
        num += f[s](n) * b[s](n - 1);
        den += f[s](n) * f[s](n) + b[s](n - 1) * b[s](n - 1);
      }
    double k = den > 0 ? -2.0 * num / den : 0.0;
    k = std::clamp(k, -1.0 + 1e-9, 1.0 - 1e-9);
    kappa(m - 1) = k;
    for (std::size_t s = 0; s < f.size(); ++s)
      for (Eigen::Index n = f[s].size() - 1; n >= m; --n) {  // downwards: b_{n−1} is still of order m−1
        const double fn = f[s](n);
        f[s](n) = fn + k * b[s](n - 1);
        b[s](n) = b[s](n - 1) + k * fn;
      }
    E *= 1.0 - k * k;
  }
  polynomial_from_reflection(kappa.data(), order, alpha.data());
  return ArNoise(-alpha, E);
}

double ArNoise::variance() const {
  double v = innovation_variance_;
  for (Eigen::Index m = 0; m < kappa_.size(); ++m) v /= 1.0 - kappa_(m) * kappa_(m);
  return v;
}

double ArNoise::psd(double f_Hz, double Ts) const {
  const double w = 2.0 * std::numbers::pi * f_Hz * Ts;
  std::complex<double> A = 1.0;
  for (Eigen::Index i = 0; i < phi_.size(); ++i) A -= phi_(i) * std::polar(1.0, -w * double(i + 1));
  return 2.0 * innovation_variance_ * Ts / std::norm(A);
}

double ArNoise::peak_frequency_Hz(double Ts, int points) const {
  const double nyquist = 0.5 / Ts, df = nyquist / points;
  int best = 1;
  double best_s = -1;
  for (int i = 1; i < points; ++i) {
    const double s = psd(i * df, Ts);
    if (s > best_s) {
      best_s = s;
      best = i;
    }
  }
  const double a = psd((best - 1) * df, Ts), b = best_s, c = psd((best + 1) * df, Ts);
  const double denom = a - 2 * b + c;
  const double shift = denom != 0 ? 0.5 * (a - c) / denom : 0.0;
  return (best + std::clamp(shift, -0.5, 0.5)) * df;
}

ArNoise::State ArNoise::start(std::mt19937_64 engine) const {
  State s{Eigen::VectorXd::Zero(order()), std::move(engine)};
  const auto ladder = predictor_ladder(kappa_);
  std::vector<double> e;
  double E = variance();
  for (int m = 0; m < order(); ++m) {
    // e_m given e_0..e_{m−1}: the order-m predictor, −α^{(m)}, with error variance E_m.
    double mean = 0;
    if (m > 0)
      for (int i = 1; i <= m; ++i) mean -= ladder[std::size_t(m - 1)](i - 1) * e[std::size_t(m - i)];
    e.push_back(mean + std::sqrt(E) * standard_normal(s.engine));
    E *= 1.0 - kappa_(m) * kappa_(m);
  }
  for (int i = 0; i < order(); ++i) s.past(i) = e[std::size_t(order() - 1 - i)];
  return s;
}

double ArNoise::step(State& s) const {
  double e = 0;
  for (Eigen::Index i = 0; i < phi_.size(); ++i) e += phi_(i) * s.past(i);
  e += std::sqrt(innovation_variance_) * standard_normal(s.engine);
  for (Eigen::Index i = s.past.size() - 1; i > 0; --i) s.past(i) = s.past(i - 1);
  if (s.past.size() > 0) s.past(0) = e;
  return e;
}

Eigen::VectorXd ArNoise::simulate(Eigen::Index n, std::uint64_t seed) const {
  State s = start(std::mt19937_64(seed));
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) x(k) = step(s);
  return x;
}

void ArNoise::save(std::ostream& o, const State& s) const {
  std::ostringstream text;
  text << s.engine;
  const std::string bytes = text.str();
  binary::write(o, std::int64_t(bytes.size()));
  o.write(bytes.data(), std::streamsize(bytes.size()));
  binary::write(o, s.past);
}

void ArNoise::load(std::istream& i, State& s) const {
  std::int64_t n = 0;
  binary::read(i, n);
  if (n <= 0 || n > (1 << 20)) throw std::runtime_error("noise record: engine state of " + std::to_string(n) + " bytes");
  std::string bytes(std::size_t(n), '\0');
  if (!i.read(bytes.data(), std::streamsize(n))) throw std::runtime_error("checkpoint truncated");
  std::istringstream text(bytes);
  text >> s.engine;
  if (!text) throw std::runtime_error("noise record: not a random engine state");
  binary::read(i, s.past, order());
}

}  // namespace panto::rom
