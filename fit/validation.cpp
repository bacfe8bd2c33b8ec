#include "fit/validation.h"

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/error.h"
#include "core/signal.h"

namespace panto::fit {

double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model) {
  PANTO_CHECK(y.size() == y_model.size() && y.size() > 0, "two series of one length");
  const double spread = (y.array() - y.mean()).matrix().norm();
  return 100.0 * (1.0 - (y - y_model).norm() / spread);
}

double sigma_ratio(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model) {
  auto sd = [](const Eigen::VectorXd& x) { return std::sqrt((x.array() - x.mean()).square().mean()); };
  return sd(y_model) / sd(y);
}

std::vector<PeriodicEstimate> periodic_response(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double Ts, int P,
                                                int skip, const std::vector<double>& frequencies) {
  PANTO_CHECK(u.size() == y.size(), "input and output aligned");
  if (P < 2) throw InputError("validation.period_samples", std::to_string(P), "expected at least 2");
  const Eigen::Index usable = u.size() - Eigen::Index(skip) * P;
  const int periods = usable > 0 ? int(usable / P) : 0;
  if (periods < 1)
    throw InputError("validation.period_samples", std::to_string(P),
                     "the run holds no whole period after the " + std::to_string(skip) + " skipped");
  Eigen::VectorXd ub = Eigen::VectorXd::Zero(P), yb = Eigen::VectorXd::Zero(P);
  for (int m = 0; m < periods; ++m) {
    ub += u.segment(Eigen::Index(skip + m) * P, P);
    yb += y.segment(Eigen::Index(skip + m) * P, P);
  }
  ub /= periods;
  yb /= periods;
  std::vector<PeriodicEstimate> out;
  for (double f : frequencies) {
    const double h = f * P * Ts;
    const long harmonic = std::lround(h);
    if (std::abs(h - double(harmonic)) > 1e-6 || harmonic < 1 || 2 * harmonic >= P)
      throw InputError("validation.frequencies_Hz", format_value(f),
                       "expected a harmonic of 1/(period_samples Ts) = " + format_value(1.0 / (P * Ts)) +
                           " Hz below Nyquist");
    PeriodicEstimate e;
    e.frequency_Hz = f;
    e.periods = periods;
    for (int n = 0; n < P; ++n) {
      const std::complex<double> w = std::polar(1.0, -2.0 * std::numbers::pi * double(harmonic) * n / P);
      e.input += ub(n) * w;
      e.output += yb(n) * w;
    }
    out.push_back(e);
  }
  return out;
}

std::vector<rom::FrequencyCheck> frequency_errors(const rom::ArxModel& model, int input, double Ts,
                                                  const std::vector<PeriodicEstimate>& measured) {
  std::vector<rom::FrequencyCheck> out;
  for (const auto& e : measured) {
    rom::FrequencyCheck c;
    c.input = input;
    c.frequency_Hz = e.frequency_Hz;
    const std::complex<double> g = model.frequency_response(input, e.frequency_Hz, Ts);
    c.model_gain = std::abs(g);
    if (std::abs(e.input) > 0) {
      const std::complex<double> gm = e.response();
      c.measured_gain = std::abs(gm);
      c.gain_ratio = c.model_gain / c.measured_gain;
      c.phase_error_rad = std::arg(g / gm);  // wrapped to (−π, π]
    }
    out.push_back(c);
  }
  return out;
}

std::vector<rom::BandEnergy> band_energies(const std::vector<Eigen::VectorXd>& y_runs,
                                           const std::vector<Eigen::VectorXd>& model_runs, double Ts, int L,
                                           const std::vector<Band>& bands) {
  PANTO_CHECK(y_runs.size() == model_runs.size(), "one model series per measured one");
  const double fs = 1.0 / Ts;
  std::vector<double> f, psd_y, psd_m;
  int segments = 0;
  for (std::size_t r = 0; r < y_runs.size(); ++r) {
    PANTO_CHECK(y_runs[r].size() == model_runs[r].size(), "series of one length");
    if (y_runs[r].size() < L) continue;
    const int seg = int((y_runs[r].size() - L) / (L / 2)) + 1;
    const Spectrum a = welch_psd(std::vector<double>(y_runs[r].data(), y_runs[r].data() + y_runs[r].size()), fs, L);
    const Spectrum b =
        welch_psd(std::vector<double>(model_runs[r].data(), model_runs[r].data() + model_runs[r].size()), fs, L);
    if (f.empty()) {
      f = a.frequency_Hz;
      psd_y.assign(f.size(), 0.0);
      psd_m.assign(f.size(), 0.0);
    }
    for (std::size_t k = 0; k < f.size(); ++k) {
      psd_y[k] += seg * a.amplitude[k];
      psd_m[k] += seg * b.amplitude[k];
    }
    segments += seg;
  }
  std::vector<rom::BandEnergy> out;
  for (const auto& band : bands) {
    rom::BandEnergy e;
    e.f_min_Hz = band.f_min_Hz;
    e.f_max_Hz = band.f_max_Hz;
    e.segments = segments;
    double sy = 0, sm = 0;
    int bins = 0;
    for (std::size_t k = 0; k < f.size(); ++k)
      if (f[k] >= band.f_min_Hz && f[k] <= band.f_max_Hz) {
        sy += psd_y[k];
        sm += psd_m[k];
        ++bins;
      }
    e.valid = segments >= kMinWelchSegments && bins > 0;
    if (e.valid) {
      const double df = fs / L;
      e.measured = sy / segments * df;
      e.model = sm / segments * df;
    }
    out.push_back(e);
  }
  return out;
}

rom::ValidationRecord validate(const TrainingSet& set, int output, const rom::ArxModel& model, const rom::ArNoise& noise,
                               const ValidationSettings& s, const ChannelScaling* scaling) {
  rom::ValidationRecord v;
  const int n0 = model.orders().first_free_sample();
  const double out_scale = scaling ? scaling->output_scale(output) : 1.0;
  std::vector<Eigen::VectorXd> measured, modelled;
  std::vector<double> y_all, det_all, sto_all;
  for (std::size_t r = 0; r < set.runs().size(); ++r) {
    const auto& run = set.runs()[r];
    v.runs.push_back(run.name);
    if (run.samples() <= n0) continue;
    const Eigen::VectorXd sim = model.simulate(run.u, run.y.col(output));
    const Eigen::Index n = run.samples() - n0;
    const Eigen::VectorXd y = run.y.col(output).tail(n), det = sim.tail(n);
    const Eigen::VectorXd sto = det + noise.simulate(n, s.noise_seed + r);
    measured.push_back(out_scale * y);
    modelled.push_back(out_scale * sto);
    y_all.insert(y_all.end(), y.data(), y.data() + n);
    det_all.insert(det_all.end(), det.data(), det.data() + n);
    sto_all.insert(sto_all.end(), sto.data(), sto.data() + n);
    if (s.periodic_input >= 0 && r == 0) {
      const auto est = periodic_response(run.u.col(s.periodic_input), run.y.col(output), set.sample_time_s(),
                                         s.period_samples, s.skip_periods, s.frequencies_Hz);
      v.frequency = frequency_errors(model, s.periodic_input, set.sample_time_s(), est);
      if (scaling)
        for (auto& c : v.frequency) {
          const double g = out_scale / scaling->input_scale(s.periodic_input);
          c.measured_gain *= g;
          c.model_gain *= g;
        }
    }
  }
  if (y_all.empty()) return v;
  const auto map = [](std::vector<double>& x) { return Eigen::Map<Eigen::VectorXd>(x.data(), Eigen::Index(x.size())); };
  v.fit_percent = fit_percent(map(y_all), map(det_all));
  v.sigma_ratio = sigma_ratio(map(y_all), map(sto_all));
  v.bands = band_energies(measured, modelled, set.sample_time_s(), s.segment_length, s.bands);
  return v;
}

}  // namespace panto::fit
