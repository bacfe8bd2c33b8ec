#include "app/model_report.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/config.h"
#include "core/json.h"
#include "fit/free_run.h"
#include "render/image.h"
#include "render/plot.h"
#include "render/report.h"
#include "rom/surrogate_model.h"

namespace panto::app {
namespace fs = std::filesystem;
using render::LinePlot;
using render::PlotSeries;
using render::ReferenceLine;

namespace {

constexpr int kWidePlot_px = 1400, kTallPlot_px = 520, kLowerPlot_px = 340;
constexpr int kCurvePoints = 600;        // of a model's PSD or frequency response
constexpr double kBodeDecades = 3.0;     // below the Nyquist frequency
constexpr double kPsdFloorOfPeak = 1e-6; // the log axis stops 6 decades under the peak
constexpr int kModeImages = 4;           // the first POD modes drawn
// An AR spectrum's maximum at either end of the band is no resonance (real poles): not marked.
constexpr double kPeakMinFractionOfNyquist = 0.01;

std::string number(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string stem(const std::string& s) {
  std::string out;
  for (char c : s) out.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_');
  return out;
}

std::string timestamp_utc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return b;
}

// The PNGs of the report, in the order the page shows them, with their captions.
class Images {
 public:
  explicit Images(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
  void add(const std::string& file, const cv::Mat& image, const std::string& caption, const std::string& section) {
    if (image.empty()) return;
    render::write_png(dir_ / file, image);
    index_.push_back({{"file", file}, {"caption", caption}, {"section", section}});
  }
  const Json& index() const { return index_; }
  void write_index() const { write_json_atomic(dir_ / "index.json", index_); }

 private:
  fs::path dir_;
  Json index_ = Json::array();
};

LinePlot plot(const std::string& title, const std::string& x_label, const std::string& y_label, int height_px = kTallPlot_px) {
  LinePlot p;
  p.width_px = kWidePlot_px;
  p.height_px = height_px;
  p.title = title;
  p.x_label = x_label;
  p.y_label = y_label;
  return p;
}

cv::Mat stacked(const cv::Mat& top, const cv::Mat& bottom) {
  cv::Mat out;
  cv::vconcat(top, bottom, out);
  return out;
}

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The frequency of the noise spectrum's peak when it is a resonance inside the band, else NaN.
double resonance_Hz(const rom::ArNoise& noise, double Ts) {
  const double nyquist = 0.5 / Ts, f = noise.order() >= 2 ? noise.peak_frequency_Hz(Ts) : 0.0;
  return f > kPeakMinFractionOfNyquist * nyquist && f < (1 - kPeakMinFractionOfNyquist) * nyquist ? f : NAN;
}

// ---------------------------------------------------------------------------------------
// figures

cv::Mat free_run_figure(const fit::FreeRun& f) {
  std::vector<double> t(std::size_t(f.measured.size()));
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = f.start_time_s + double(k) * f.every * f.sample_time_s;
  LinePlot top = plot(f.output + " on " + f.run + " (" + (f.validation ? "validation" : "training") + " run): fit " +
                          number(f.fit_percent, 3) + " %",
                      "time (s)", f.output + " (" + f.unit + ")");
  top.series.push_back(render::make_series("measured", t, values(f.measured)));
  top.series.push_back(render::make_series("simulated (free run)", t, values(f.simulated)));
  top.series.back().width_px = 1.5;
  LinePlot bottom = plot("", "time (s)", "residual (" + f.unit + ")", kLowerPlot_px);
  bottom.series.push_back(render::make_series("measured − simulated", t, values(f.residual())));
  bottom.series.back().colour_bgr = render::palette_bgr(3);
  bottom.series.back().width_px = 1.0;
  bottom.reference_lines.push_back({0.0, "", cv::Scalar(0, 0, 0), render::LineDash::kDotted});
  return stacked(render::render_plot(top), render::render_plot(bottom));
}

cv::Mat residual_psd_figure(const rom::OutputModel& o, double Ts, const fit::ResidualPsd* welch) {
  const double nyquist = 0.5 / Ts;
  LinePlot p = plot("Residual spectrum of " + o.name + " and its AR(" + std::to_string(o.noise.order()) + ") model",
                    "frequency (Hz)", "PSD ((" + o.unit + ")²/Hz)");
  p.log_y = true;
  if (welch)
    for (std::size_t k = 0; k < welch->frequency_Hz.size(); ++k) {
      if (k == 0 && welch->frequency_Hz.size() > 1) continue;  // the segment means are removed: no DC
      if (p.series.empty())
        p.series.push_back(render::make_series("residual, Welch (" + std::to_string(welch->segments) + " segments of " +
                                                   std::to_string(welch->segment_length) + ")",
                                               {}, {}));
      p.series.back().x.push_back(welch->frequency_Hz[k]);
      p.series.back().y.push_back(welch->psd[k]);
    }
  PlotSeries ar = render::make_series("AR model: 2 σ_w² Ts scale² / |A|²", {}, {});
  ar.colour_bgr = render::palette_bgr(1);
  ar.width_px = 2.5;
  for (int k = 1; k < kCurvePoints; ++k) {
    const double f = nyquist * k / kCurvePoints;
    ar.x.push_back(f);
    ar.y.push_back(o.scale * o.scale * o.noise.psd(f, Ts));
  }
  if (o.noise.innovation_variance() > 0) p.series.push_back(ar);
  double peak = 0, low = INFINITY;
  for (const PlotSeries& s : p.series)
    for (double v : s.y)
      if (v > 0) peak = std::max(peak, v), low = std::min(low, v);
  if (!(peak > 0)) return {};
  p.y_range = std::make_pair(std::max(low, peak * kPsdFloorOfPeak), 2 * peak);
  for (PlotSeries& s : p.series)
    for (double& v : s.y) v = std::max(v, p.y_range->first);
  p.x_range = std::make_pair(0.0, nyquist);
  if (const double f_peak = resonance_Hz(o.noise, Ts); std::isfinite(f_peak))
    p.reference_lines.push_back({f_peak, "AR peak " + number(f_peak, 4) + " Hz", cv::Scalar(40, 40, 210),
                                 render::LineDash::kDashed, true});
  return render::render_plot(p);
}

Eigen::VectorXcd noise_poles(const rom::ArNoise& noise) {
  // e_k = Σ φ_i e_{k−i} + w_k has the denominator of an ARX model with a = φ and no input
  return rom::ArxModel(rom::ArxOrders{noise.order(), {}, {}}, noise.coefficients(), {}).poles();
}

cv::Mat pole_map(const rom::OutputModel& o) {
  LinePlot p = plot("Poles of " + o.name + " in the z-plane", "Re z", "Im z", 820);
  p.x_range = p.y_range = std::make_pair(-1.1, 1.1);
  PlotSeries circle = render::make_series("unit circle", {}, {});
  for (int k = 0; k <= 360; ++k) {
    circle.x.push_back(std::cos(k * std::numbers::pi / 180));
    circle.y.push_back(std::sin(k * std::numbers::pi / 180));
  }
  circle.colour_bgr = cv::Scalar(150, 150, 150);
  circle.width_px = 1.5;
  p.series.push_back(circle);
  auto scatter = [&](const Eigen::VectorXcd& z, const std::string& label, int colour) {
    if (z.size() == 0) return;
    PlotSeries s = render::make_series(label, {}, {});
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      s.x.push_back(z(i).real());
      s.y.push_back(z(i).imag());
    }
    s.markers = true;
    s.width_px = 0;
    s.colour_bgr = render::palette_bgr(colour);
    p.series.push_back(s);
  };
  scatter(noise_poles(o.noise), "noise AR(" + std::to_string(o.noise.order()) + ")", 1);
  scatter(o.model.poles(), "ARX, na = " + std::to_string(o.model.orders().na), 0);
  p.reference_lines.push_back({0.0, "", cv::Scalar(190, 190, 190), render::LineDash::kDotted});
  p.reference_lines.push_back({0.0, "", cv::Scalar(190, 190, 190), render::LineDash::kDotted, true});
  p.width_px = 820;
  const cv::Rect a = render::layout_plot(p).frame.area_px;
  p.width_px += a.height - a.width;  // a square data area: the circle is round
  return render::render_plot(p);
}

// Gain and phase of input j → output o in physical units, 10^-kBodeDecades of the Nyquist
// frequency (or below the lowest measured point) to it; empty when the input is unused.
cv::Mat bode_figure(const rom::SurrogateModel& m, int o, int j) {
  const rom::OutputModel& om = m.outputs[std::size_t(o)];
  const rom::InputChannel& in = m.inputs[std::size_t(j)];
  if (om.model.orders().nb[std::size_t(j)] == 0) return {};
  const double Ts = m.sample_time_s, nyquist = 0.5 / Ts, g = om.scale / in.scale;
  double f_lo = nyquist * std::pow(10.0, -kBodeDecades);
  std::vector<const rom::FrequencyCheck*> measured;
  for (const auto& c : om.validation.frequency)
    if (c.input == j && c.frequency_Hz > 0) {
      measured.push_back(&c);
      f_lo = std::min(f_lo, 0.5 * c.frequency_Hz);
    }
  std::vector<double> f;
  for (int k = 0; k < kCurvePoints; ++k) f.push_back(f_lo * std::pow(0.999 * nyquist / f_lo, double(k) / (kCurvePoints - 1)));
  std::vector<double> gain, phase_deg;
  double previous = 0, turns = 0;
  for (const auto& pt : om.model.frequency_response(j, f, Ts)) {
    if (!phase_deg.empty()) turns += std::round((previous - pt.phase_rad) / (2 * std::numbers::pi));
    previous = pt.phase_rad;
    gain.push_back(g * pt.gain);
    phase_deg.push_back((pt.phase_rad + 2 * std::numbers::pi * turns) * 180 / std::numbers::pi);
  }
  const std::string title = in.name + " → " + om.name;
  LinePlot top = plot("Frequency response " + title, "frequency (Hz)", "gain (" + om.unit + " per " + in.unit + ")");
  LinePlot bottom = plot("", "frequency (Hz)", "phase (°)", kLowerPlot_px + 60);
  top.log_x = top.log_y = bottom.log_x = true;
  top.series.push_back(render::make_series("model", f, gain));
  bottom.series.push_back(render::make_series("model", f, phase_deg));
  if (!measured.empty()) {
    PlotSeries mg = render::make_series("measured (periodic response)", {}, {}), mp = mg;
    for (const rom::FrequencyCheck* c : measured) {
      // the model's phase there, on the unwrapped branch of the curve
      const std::size_t k = std::size_t(std::lower_bound(f.begin(), f.end(), c->frequency_Hz) - f.begin());
      const double near = phase_deg[std::min(k, f.size() - 1)] * std::numbers::pi / 180;
      double model = std::arg(om.model.frequency_response(j, c->frequency_Hz, Ts));
      model += 2 * std::numbers::pi * std::round((near - model) / (2 * std::numbers::pi));
      mg.x.push_back(c->frequency_Hz);
      mg.y.push_back(c->measured_gain);
      mp.x.push_back(c->frequency_Hz);
      mp.y.push_back((model - c->phase_error_rad) * 180 / std::numbers::pi);
    }
    for (PlotSeries* s : {&mg, &mp}) {
      s->markers = true;
      s->width_px = 0;
      s->colour_bgr = render::palette_bgr(3);
    }
    top.series.push_back(mg);
    bottom.series.push_back(mp);
  }
  bottom.legend = false;
  if (*std::max_element(gain.begin(), gain.end()) <= 0) return {};
  return stacked(render::render_plot(top), render::render_plot(bottom));
}

cv::Mat pod_energy_figure(const rom::PodField& f) {
  const rom::Pod& pod = f.pod;
  if (pod.modes_kept() == 0 || !(pod.fluctuating_energy() > 0)) return {};
  std::string title = "POD energy of " + f.field;
  for (const double fraction : {0.90, 0.99})
    if (const int r = pod.modes_for_energy_fraction(fraction); r > 0)
      title += (fraction < 0.95 ? ": " : ", ") + number(100 * fraction, 3) + " % in " + std::to_string(r) + " modes";
  LinePlot p = plot(title, "modes", "energy fraction (1)");
  const Eigen::VectorXd cumulative = pod.cumulative_energy_fraction();
  PlotSeries c = render::make_series("cumulative", {}, {}), each = render::make_series("each mode", {}, {});
  for (int i = 0; i < pod.modes_kept(); ++i) {
    c.x.push_back(i + 1);
    c.y.push_back(cumulative(i));
    each.x.push_back(i + 1);
    each.y.push_back(pod.energies()(i) / pod.fluctuating_energy());
  }
  c.markers = each.markers = true;
  each.width_px = 0;
  p.series = {c, each};
  p.x_range = std::make_pair(0.0, pod.modes_kept() + 1.0);  // whole-number ticks
  p.y_range = std::make_pair(0.0, 1.05);
  for (const double fraction : {0.90, 0.99}) {
    const cv::Scalar colour = fraction < 0.95 ? cv::Scalar(40, 150, 40) : cv::Scalar(40, 40, 210);
    p.reference_lines.push_back({fraction, number(100 * fraction, 3) + " %", colour});
    if (const int r = pod.modes_for_energy_fraction(fraction); r > 0)
      p.reference_lines.push_back({double(r), "", colour, render::LineDash::kDotted, true});
  }
  return render::render_plot(p);
}

// Component c of a POD vector (the fields stacked one raster each: PodField::components) drawn
// on the raster; points left out (weight 0) are grey.
cv::Mat raster_image(const rom::PodField& f, const Eigen::VectorXd& v, int c, const std::string& title,
                     const std::string& colour_label, bool signed_values) {
  const rom::PodRaster& r = f.raster;
  render::HeatMap h;
  h.title = title;
  h.x_label = "x (m)";
  h.y_label = "y (m)";
  h.colour_label = colour_label;
  for (int i = 0; i < r.nx; ++i) h.x.push_back(r.origin_m.x() + i * r.spacing_m.x());
  for (int j = 0; j < r.ny; ++j) h.y.push_back(r.origin_m.y() + j * r.spacing_m.y());
  const Eigen::Index n = r.size(), first = Eigen::Index(c) * n;
  h.values.resize(std::size_t(n));
  for (Eigen::Index p = 0; p < n; ++p) h.values[std::size_t(p)] = f.pod.weights()(first + p) > 0 ? v(first + p) : NAN;
  h.colormap = signed_values ? render::ColormapKind::kCoolWarm : render::ColormapKind::kViridis;
  h.symmetric_range = signed_values;
  h.annotate = false;
  // the data area keeps the raster's aspect: about 900 px wide inside a 1200 px image
  const double aspect = (r.ny * r.spacing_m.y()) / (r.nx * r.spacing_m.x());
  h.height_px = int(std::clamp(900 * aspect + 140, 320.0, 1400.0));
  return render::render_heat_map(h);
}

// ---------------------------------------------------------------------------------------
// tables

void model_tables(render::HtmlReport& page, const rom::SurrogateModel& m) {
  page.heading("Inputs");
  std::vector<std::vector<std::string>> rows;
  for (const auto& in : m.inputs) rows.push_back({in.name, in.unit, number(in.offset, 6), number(in.scale, 6)});
  page.table({"input", "unit", "offset", "scale"}, rows);

  page.heading("Outputs");
  rows.clear();
  for (const auto& o : m.outputs) {
    const rom::ArxOrders& ord = o.model.orders();
    std::string nb, delay;
    for (std::size_t j = 0; j < ord.nb.size(); ++j) {
      // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "" + to_string(…)
      nb.append(j ? ", " : "").append(std::to_string(ord.nb[j]));
      delay.append(j ? ", " : "").append(std::to_string(ord.delay[j]));
    }
    double largest = 0;
    for (const auto& p : o.model.poles()) largest = std::max(largest, std::abs(p));
    std::string runs;
    for (const auto& r : o.validation.runs) runs += (runs.empty() ? "" : ", ") + r;
    rows.push_back({o.name, o.unit, number(o.mean, 6), number(o.scale, 6), std::to_string(ord.na), nb, delay,
                    o.with_constant ? "yes" : "no", number(largest, 5), number(o.validation.fit_percent, 4),
                    number(o.validation.sigma_ratio, 4), std::to_string(o.noise.order()), number(o.noise.sigma() * o.scale, 4),
                    number(resonance_Hz(o.noise, m.sample_time_s), 4), runs});
  }
  page.table({"output", "unit", "mean", "scale", "na", "nb", "delay", "constant", "largest |pole|", "fit %", "σ ratio",
              "noise order", "noise σ", "noise peak (Hz)", "validated on"},
             rows);

  for (const auto& o : m.outputs) {
    page.heading("Coefficients of " + o.name, 3);
    const std::vector<std::string> names = o.model.parameter_names(o.with_constant);
    const Eigen::VectorXd theta = o.model.parameters(o.with_constant);
    rows.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const Eigen::Index k = Eigen::Index(i);
      const double se = o.covariance.size() ? std::sqrt(std::max(0.0, o.covariance(k, k))) : rom::kNotComputed;
      rows.push_back({names[i], number(theta(k), 6), number(se, 3),
                      std::isfinite(se) && theta(k) != 0 ? number(100 * se / std::abs(theta(k)), 3) : "–"});
    }
    page.table({"parameter", "value", "standard error", "relative (%)"}, rows);
    page.paragraph("Model units (inputs and output normalised by their offsets and scales). Covariance: " +
                   (o.covariance.size() ? o.covariance_method : std::string("not computed")) + ".");
    rows.clear();
    for (const auto& z : o.model.poles()) {
      const std::complex<double> s = std::log(z) / m.sample_time_s;  // the continuous-time pole
      const double fn = std::abs(s) / (2 * std::numbers::pi), zeta = std::abs(s) > 0 ? -s.real() / std::abs(s) : NAN;
      rows.push_back({number(z.real(), 6) + (z.imag() < 0 ? " − " : " + ") + number(std::abs(z.imag()), 6) + "i",
                      number(std::abs(z), 6), std::isfinite(fn) ? number(fn, 5) : "–", number(zeta, 4)});
    }
    if (!rows.empty()) page.table({"pole z", "|z|", "natural frequency (Hz)", "damping ratio"}, rows);
  }

  page.heading("Solver");
  rows.clear();
  for (const auto& o : m.outputs)
    rows.push_back({o.name, o.fit.termination, std::to_string(o.fit.iterations), number(o.fit.initial_cost, 6),
                    number(o.fit.final_cost, 6), number(o.fit.time_s, 3), o.fit.usable ? "yes" : "no", o.fit.loss,
                    number(o.fit.loss_scale, 4), o.fit.message});
  page.table({"output", "termination", "iterations", "initial cost", "final cost", "time (s)", "usable", "loss",
              "loss scale", "message"},
             rows);

  rows.clear();
  for (const auto& o : m.outputs)
    for (const auto& c : o.validation.frequency)
      rows.push_back({o.name, m.inputs[std::size_t(c.input)].name, number(c.frequency_Hz, 5), number(c.measured_gain, 5),
                      number(c.model_gain, 5), number(c.gain_ratio, 4), number(c.phase_error_rad * 180 / std::numbers::pi, 4)});
  if (!rows.empty()) {
    page.heading("Frequency checks (validation)");
    page.table({"output", "input", "frequency (Hz)", "measured gain", "model gain", "model / measured", "phase error (°)"},
               rows);
  }
  rows.clear();
  for (const auto& o : m.outputs)
    for (const auto& b : o.validation.bands)
      rows.push_back({o.name, number(b.f_min_Hz, 4) + "–" + number(b.f_max_Hz, 4) + " Hz", number(b.measured, 5),
                      number(b.model, 5), b.valid ? number(b.model / b.measured, 4) : "–", std::to_string(b.segments),
                      b.valid ? "yes" : "no"});
  if (!rows.empty()) {
    page.heading("Band energies (validation)");
    page.table({"output", "band", "measured (unit²)", "model (unit²)", "model / measured", "segments", "valid"}, rows);
  }

  page.heading("Training runs");
  rows.clear();
  for (const auto& r : m.training_runs) rows.push_back({r.name, r.case_hash, std::to_string(r.samples)});
  page.table({"run", "case hash", "samples at Ts"}, rows);

  if (!m.pod.empty()) {
    page.heading("POD fields");
    rows.clear();
    for (const auto& f : m.pod) {
      const std::string raster = f.raster.nx > 0 ? std::to_string(f.raster.nx) + " × " + std::to_string(f.raster.ny) + " at " +
                                                       number(f.raster.spacing_m.x(), 4) + " × " + number(f.raster.spacing_m.y(), 4) + " m"
                                                 : "–";
      rows.push_back({f.field, f.unit, std::to_string(f.pod.points()), std::to_string(f.pod.modes_kept()),
                      number(f.pod.fluctuating_energy(), 5), std::to_string(f.pod.modes_for_energy_fraction(0.90)),
                      std::to_string(f.pod.modes_for_energy_fraction(0.99)), raster});
    }
    page.table({"field", "unit", "points", "modes kept", "fluctuating energy", "modes for 90 %", "modes for 99 %", "raster"},
               rows);
  }
}

void fit_records_table(render::HtmlReport& page, const fit::FitRecords& records) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& f : records.runs)
    rows.push_back({f.output, f.run, f.validation ? "validation" : "training", std::to_string(f.measured.size()),
                    std::to_string(f.every), number(f.fit_percent, 4)});
  page.table({"output", "run", "role", "samples shown", "every", "fit %"}, rows);
}

}  // namespace

bool is_model_directory(const fs::path& dir) { return fs::is_regular_file(dir / "surrogate.json"); }

fs::path write_model_report(const fs::path& model_dir) {
  // a dimensionless model is shown as the physical model of the speed it was first checked at
  const rom::SurrogateModel stored = rom::read_surrogate(model_dir);
  const rom::ValidationRecord& first_check = stored.outputs.front().validation;
  const bool dimensionless = stored.form == rom::SurrogateForm::kDimensionless;
  if (dimensionless && !(first_check.speed_mps > 0))
    throw InputError(model_dir.string() + ": a dimensionless model without the speed of its check (train it again)");
  const rom::SurrogateModel m =
      dimensionless ? rom::at_speed(stored, first_check.speed_mps, first_check.density_kg_per_m3) : stored;
  const fit::FitRecords records = fit::read_fit_records(model_dir);
  Images images(model_dir / "images");

  for (const auto& o : m.outputs)
    for (const auto& f : records.runs)
      if (f.output == o.name)
        images.add("free_run_" + stem(o.name) + "_" + stem(f.run) + ".png", free_run_figure(f),
                   "Measured and simulated " + o.name + " on the " + (f.validation ? "validation" : "training") + " run " +
                       f.run + " (the model's free run: its deterministic part, first lags from the measurement), and "
                       "the residual; fit % over every sample" +
                       (f.every > 1 ? "; every " + std::to_string(f.every) + "th sample drawn." : "."),
                   "Free run");
  for (const auto& o : m.outputs) {
    const auto it = records.residual_psd.find(o.name);
    images.add("residual_psd_" + stem(o.name) + ".png",
               residual_psd_figure(o, m.sample_time_s, it == records.residual_psd.end() ? nullptr : &it->second),
               "Welch PSD of the residual of " + o.name + " (measured − simulated, every sample of the runs above) and "
               "the PSD of the model's AR(" + std::to_string(o.noise.order()) + ") residual process.",
               "Residual spectrum");
  }
  for (const auto& o : m.outputs)
    images.add("poles_" + stem(o.name) + ".png", pole_map(o),
               "Poles of the ARX model of " + o.name + " and of its noise AR model in the z-plane, with the unit circle.",
               "Poles");
  for (std::size_t o = 0; o < m.outputs.size(); ++o)
    for (std::size_t j = 0; j < m.inputs.size(); ++j)
      images.add("bode_" + stem(m.inputs[j].name) + "_" + stem(m.outputs[o].name) + ".png", bode_figure(m, int(o), int(j)),
                 "Gain and phase of " + m.inputs[j].name + " → " + m.outputs[o].name +
                     " (physical units" +
                     (dimensionless ? ": the dimensionless model at " + number(first_check.speed_mps, 4) + " m/s, its first check" : "") +
                     ") up to the Nyquist frequency " + number(0.5 / m.sample_time_s, 4) + " Hz" +
                     (m.outputs[o].validation.frequency.empty() ? "." : ", with the measured periodic-response points."),
                 "Frequency response");
  for (const auto& f : m.pod) {
    images.add("pod_energy_" + stem(f.field) + ".png", pod_energy_figure(f),
               "Cumulative and per-mode energy fraction of the POD of " + f.field + ", with the 90 and 99 % marks.", "POD");
    if (f.raster.nx < 1) continue;
    const std::vector<std::string> parts = f.components.empty() ? std::vector<std::string>{f.field} : f.components;
    for (std::size_t c = 0; c < parts.size(); ++c) {
      const std::string& name = parts[c];
      images.add("pod_mean_" + stem(name) + ".png",
                 raster_image(f, f.pod.mean(), int(c), "Mean " + name, name + " (" + f.unit + ")", false),
                 "Mean of " + name + " on its raster (grey: points left out).", "POD");
      for (int i = 0; i < std::min(kModeImages, f.pod.modes_kept()); ++i) {
        const double share = f.pod.fluctuating_energy() > 0 ? 100 * f.pod.energies()(i) / f.pod.fluctuating_energy() : NAN;
        images.add("pod_mode_" + stem(name) + "_" + std::to_string(i + 1) + ".png",
                   raster_image(f, f.pod.modes().col(i), int(c),
                                "POD mode " + std::to_string(i + 1) + " of " + f.field + ", " + name + " (" + number(share, 3) +
                                    " % of the energy)",
                                "mode (1/m)", true),
                   "POD mode " + std::to_string(i + 1) + " of " + f.field + ": its " + name +
                       " part (area-weighted orthonormal over all components, 1/m).",
                   "POD");
      }
    }
  }
  images.write_index();

  render::HtmlReport page("panto surrogate model — " + (m.description.empty() ? model_dir.filename().string() : m.description));
  page.paragraph("Model directory: " + fs::absolute(model_dir).lexically_normal().string() + " · sample time " +
                 format_value(m.sample_time_s) + " s · report written " + timestamp_utc());
  model_tables(page, m);
  page.heading("Fit records");
  if (records.runs.empty())
    page.paragraph("No fit records in " + (model_dir / "fit").string() +
                   " (a model trained before panto rom train kept them): the free-run plots are left out and the residual "
                   "spectrum shows the AR model alone. Train the model again to get them.");
  else
    fit_records_table(page, records);
  std::string section;
  for (const Json& e : images.index()) {
    if (e["section"].get<std::string>() != section) {
      section = e["section"].get<std::string>();
      page.heading(section);
    }
    const std::string file = e["file"].get<std::string>();
    page.image(render::png_data_uri(model_dir / "images" / file), e["caption"].get<std::string>() + " (images/" + file + ")");
  }
  if (fs::is_regular_file(model_dir / "train_summary.json")) {
    std::ifstream in(model_dir / "train_summary.json");
    std::stringstream text;
    text << in.rdbuf();
    page.heading("Training summary");
    page.preformatted(text.str(), "train_summary.json");
  }
  const fs::path out = model_dir / "report.html";
  write_text_atomic(out, page.html());
  return out;
}

}  // namespace panto::app
