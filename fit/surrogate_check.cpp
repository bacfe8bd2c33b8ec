#include "fit/surrogate_check.h"

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/error.h"
#include "core/json.h"
#include "core/signal.h"
#include "fit/periodic.h"

namespace panto::fit {

ChannelScaling model_scaling(const rom::SurrogateModel& m) {
  const Eigen::Index ni = Eigen::Index(m.inputs.size()), no = Eigen::Index(m.outputs.size());
  ChannelScaling sc;
  sc.input_offset.resize(ni);
  sc.input_scale.resize(ni);
  sc.output_mean.resize(no);
  sc.output_scale.resize(no);
  for (Eigen::Index j = 0; j < ni; ++j) {
    sc.input_offset(j) = m.inputs[std::size_t(j)].offset;
    sc.input_scale(j) = m.inputs[std::size_t(j)].scale;
  }
  for (Eigen::Index o = 0; o < no; ++o) {
    sc.output_mean(o) = m.outputs[std::size_t(o)].mean;
    sc.output_scale(o) = m.outputs[std::size_t(o)].scale;
  }
  return sc;
}

namespace {

double mean(const Eigen::VectorXd& x) { return x.mean(); }
double sigma(const Eigen::VectorXd& x) { return std::sqrt((x.array() - x.mean()).square().mean()); }
std::vector<double> to_std(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

double wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

}  // namespace

rom::ValidationRecord check_output(const TrainingRun& run, const rom::SurrogateModel& m, int output,
                                   const CheckSettings& s) {
  if (m.form != rom::SurrogateForm::kPhysical)
    throw InputError("model.form", "\"dimensionless\"", "a physical model (rom::at_speed at the run's speed)");
  if (run.u.cols() != Eigen::Index(m.inputs.size()) || run.y.cols() != Eigen::Index(m.outputs.size()))
    throw InputError("run '" + run.name + "'", std::to_string(run.u.cols()) + " inputs, " + std::to_string(run.y.cols()) + " outputs",
                     "the model's " + std::to_string(m.inputs.size()) + " and " + std::to_string(m.outputs.size()));
  const double Ts = m.sample_time_s;
  const ChannelScaling sc = model_scaling(m);
  const rom::OutputModel& om = m.outputs[std::size_t(output)];
  Eigen::MatrixXd u(run.u.rows(), run.u.cols());
  for (Eigen::Index j = 0; j < u.cols(); ++j) u.col(j) = (run.u.col(j).array() - sc.input_offset(j)) / sc.input_scale(j);
  const Eigen::VectorXd y = run.y.col(output);
  const Eigen::VectorXd y_model_units = (y.array() - om.mean) / om.scale;
  const Eigen::VectorXd det = (om.mean + om.scale * om.model.simulate(u, y_model_units).array()).matrix();

  rom::ValidationRecord v;
  v.runs.push_back(run.name);
  const int n0 = om.model.orders().first_free_sample();
  const Eigen::Index n = y.size() - n0;
  if (n < 2) return v;
  const Eigen::VectorXd noise = om.scale * om.noise.simulate(n, s.noise_seed);
  const Eigen::VectorXd y_tail = y.tail(n), sto = det.tail(n) + noise;
  // The model's mean and σ are its expected ones: the deterministic part on the run's inputs
  // plus the residual's stationary variance. One realisation of a narrow shedding peak over a
  // record of a few hundred cycles scatters by tens of per cent (docs/surrogate.md); the
  // realisation stays for the spectrum and the shedding peak.
  v.measured_mean = mean(y_tail);
  v.model_mean = mean(det.tail(n));
  v.measured_sigma = sigma(y_tail);
  v.model_sigma = std::sqrt(std::pow(sigma(det.tail(n)), 2) + std::pow(om.scale * om.noise.sigma(), 2));
  v.sigma_ratio = v.model_sigma / v.measured_sigma;
  const double fs = 1.0 / Ts;
  if (s.band_Hz < 0.5 * fs) {
    v.measured_peak_Hz = dominant_frequency_Hz(to_std(y_tail), fs, s.band_Hz, 0.5 * fs);
    v.model_peak_Hz = dominant_frequency_Hz(to_std(sto), fs, s.band_Hz, 0.5 * fs);
  }
  v.bands = band_energies({y_tail}, {sto}, Ts, s.segment_length, s.bands);

  if (s.period_s > 0) {
    char basis[80];
    std::snprintf(basis, sizeof basis, "periodic part below %g Hz less its mean", s.band_Hz);
    v.fit_basis = basis;
    const PeriodicPart py = periodic_part(y, Ts, s.period_s, 0, s.band_Hz, "check");
    const PeriodicPart pm = periodic_part(det, Ts, s.period_s, 0, s.band_Hz, "check");
    const Eigen::Index whole = Eigen::Index(std::floor(py.periods * s.period_s / Ts + 1e-9));
    // the response to the motion: each periodic part less its own mean (the means are judged
    // with the stochastic part)
    PeriodicPart py0 = py, pm0 = pm;
    py0.coefficients(0) = pm0.coefficients(0) = 0;
    v.fit_percent = fit_percent(py0.series(whole, Ts), pm0.series(whole, Ts));
    for (int j = 0; j < int(u.cols()); ++j) {
      const PeriodicPart pu = periodic_part(run.u.col(j), Ts, s.period_s, 0, s.band_Hz, "check");
      for (int line : excited_lines(pu)) {
        rom::FrequencyCheck c;
        c.input = j;
        c.frequency_Hz = line / s.period_s;
        const std::complex<double> measured = py.coefficients(line) / pu.coefficients(line);
        const std::complex<double> model =
            om.model.frequency_response(j, c.frequency_Hz, Ts) * (om.scale / sc.input_scale(j));
        c.measured_gain = std::abs(measured);
        c.model_gain = std::abs(model);
        c.gain_ratio = c.model_gain / c.measured_gain;
        c.phase_error_rad = wrap(std::arg(model) - std::arg(measured));
        c.measured_relative_error = py.standard_errors(line) / std::abs(py.coefficients(line));
        v.frequency.push_back(c);
      }
    }
  } else {
    v.fit_percent = fit_percent(y_tail, det.tail(n));
  }
  return v;
}

Json check_json(const rom::ValidationRecord& v) {
  Json lines = Json::array();
  for (const auto& c : v.frequency)
    lines.push_back({{"input", c.input},
                     {"frequency_Hz", c.frequency_Hz},
                     {"measured_gain", c.measured_gain},
                     {"model_gain", c.model_gain},
                     {"gain_ratio", c.gain_ratio},
                     {"phase_error_deg", c.phase_error_rad * 180 / 3.141592653589793},
                     {"measured_relative_error", c.measured_relative_error}});
  return {{"run", v.runs.empty() ? "" : v.runs.front()},
          {"fit_basis", v.fit_basis},
          {"fit_percent", v.fit_percent},
          {"mean", {{"measured", v.measured_mean}, {"model", v.model_mean}}},
          {"sigma", {{"measured", v.measured_sigma}, {"model", v.model_sigma}}},
          {"peak_Hz", {{"measured", v.measured_peak_Hz}, {"model", v.model_peak_Hz}}},
          {"lines", lines}};
}


}  // namespace panto::fit
