#include "render/spectrum.h"

#include <cmath>
#include <complex>
#include <limits>

#include "core/error.h"
#include "core/units.h"

namespace panto::render {

namespace {
void fft_in_place(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * kPi / double(len);
    const std::complex<double> w_len(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= w_len;
      }
    }
  }
}
}  // namespace

double Spectrum::dominant_frequency_Hz(double min_frequency_Hz) const {
  double best = -1.0, f = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < psd.size(); ++k)
    if (frequency_Hz[k] > min_frequency_Hz && psd[k] > best) {
      best = psd[k];
      f = frequency_Hz[k];
    }
  return f;
}

Spectrum welch_psd(const std::vector<double>& samples, double dt_s, int max_segment_length) {
  if (samples.size() < 16)
    throw InputError("welch_psd samples", std::to_string(samples.size()), "at least 16");
  if (!(dt_s > 0)) throw InputError("welch_psd dt_s", std::to_string(dt_s), "must be > 0");
  int n_seg = 8;
  while (2 * n_seg <= max_segment_length && 2 * n_seg <= int(samples.size() / 2)) n_seg *= 2;
  double mean = 0.0;
  for (double v : samples) mean += v;
  mean /= double(samples.size());
  std::vector<double> window(static_cast<std::size_t>(n_seg));
  double w2 = 0.0;
  for (int i = 0; i < n_seg; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * i / n_seg);  // periodic Hann
    w2 += window[i] * window[i];
  }
  const double fs = 1.0 / dt_s;
  Spectrum s;
  s.segment_length = n_seg;
  const int bins = n_seg / 2 + 1;
  s.psd.assign(static_cast<std::size_t>(bins), 0.0);
  s.frequency_Hz.resize(static_cast<std::size_t>(bins));
  for (int k = 0; k < bins; ++k) s.frequency_Hz[k] = k * fs / n_seg;
  std::vector<std::complex<double>> buf(static_cast<std::size_t>(n_seg));
  for (std::size_t start = 0; start + std::size_t(n_seg) <= samples.size(); start += std::size_t(n_seg / 2)) {
    for (int i = 0; i < n_seg; ++i) buf[i] = (samples[start + std::size_t(i)] - mean) * window[i];
    fft_in_place(buf);
    for (int k = 0; k < bins; ++k) {
      const double scale = (k == 0 || k == n_seg / 2) ? 1.0 : 2.0;
      s.psd[k] += scale * std::norm(buf[k]) / (fs * w2);
    }
    ++s.segments;
  }
  for (double& v : s.psd) v /= s.segments;
  return s;
}

}  // namespace panto::render
