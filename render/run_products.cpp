#include "render/run_products.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/csv.h"
#include "core/json.h"
#include "render/field_figure.h"
#include "render/image.h"
#include "render/plot.h"
#include "render/report.h"
#include "render/vts_reader.h"
#include "core/signal.h"

namespace panto::render {

namespace fs = std::filesystem;

namespace {

// EN 50367 limit used by the paper (§4.2.3.2): maximum contact force, AC lines.
constexpr double kEn50367MaxContactForce_N = 350.0;
// EN 50317/50318 evaluate contact forces up to 20 Hz; the spectra of a pcs run reach past it to
// show the dropper-passing harmonics: at least this, and three times the dropper passing.
constexpr double kSpectrumMaxFrequency_Hz = 50.0;
constexpr double kSpectrumMinFrequency_Hz = 0.2;  // skips the mean-removal leakage at DC
constexpr int kTimePlotWidth_px = 1400, kTimePlotHeight_px = 560;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error("run directory " + path.string() + ": " + what);
}

struct Run {
  fs::path dir;
  Json summary;
  std::string kind, case_name;
};

Run open_run(const fs::path& dir) {
  if (!fs::is_directory(dir)) fail(dir, "not a directory (expected a run directory with summary.json)");
  const fs::path summary_path = dir / "summary.json";
  if (!fs::is_regular_file(summary_path)) fail(dir, "summary.json missing");
  Run run;
  run.dir = dir;
  try {
    std::ifstream in(summary_path);
    run.summary = Json::parse(in);
  } catch (const std::exception& e) {
    fail(summary_path, std::string("invalid JSON: ") + e.what());
  }
  if (!run.summary.is_object() || !run.summary.contains("kind") || !run.summary["kind"].is_string())
    fail(summary_path, "\"kind\" missing: expected \"pcs\" or \"sweep\"");
  run.kind = run.summary["kind"].get<std::string>();
  run.case_name = run.summary.value("case", std::string(dir.filename().string()));
  return run;
}

CsvTable load_csv(const fs::path& path) {
  if (!fs::is_regular_file(path)) fail(path.parent_path(), path.filename().string() + " missing");
  try {
    return read_csv(path);
  } catch (const std::exception& e) {
    fail(path, e.what());
  }
}

// "contact_force.std_N" → "contact force std (N)"
std::string pretty_name(const std::string& name) {
  static const std::map<std::string, std::string> kUnits = {
      {"N", "N"},       {"mm", "mm"},     {"m", "m"},         {"Hz", "Hz"},     {"percent", "%"},
      {"ms", "ms"},     {"s", "s"},       {"kg", "kg"},       {"N_per_m", "N/m"}, {"mps", "m/s"},
      {"kmh", "km/h"},  {"deg", "°"},     {"mps2", "m/s²"},   {"Ns_per_m", "N·s/m"}};
  std::string base = name, unit;
  for (const auto& [suffix, shown] : kUnits) {
    const std::string tail = "_" + suffix;
    if (name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0 &&
        (unit.empty() || suffix.size() > unit.size())) {
      base = name.substr(0, name.size() - tail.size());
      unit = suffix;
    }
  }
  std::replace(base.begin(), base.end(), '_', ' ');
  std::replace(base.begin(), base.end(), '.', ' ');
  return unit.empty() ? base : base + " (" + kUnits.at(unit) + ")";
}

std::string number(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string json_cell(const Json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return number(v.get<double>(), 5);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "–";
  return v.dump();
}

const Json* find(const Json& j, const std::string& dotted) {
  const Json* cur = &j;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
  }
  return cur;
}

double json_number(const Json& j, const std::string& dotted) {
  const Json* v = find(j, dotted);
  return v && v->is_number() ? v->get<double>() : std::nan("");
}

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [factor](double x) { return x * factor; });
  return out;
}

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
  if (d.empty()) return std::nan("");
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  return d[d.size() / 2];
}

bool varies(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  return hi > lo;
}

struct ImageEntry {
  std::string file, caption, section;
};

class ImageWriter {
 public:
  explicit ImageWriter(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
  void add(const std::string& file, const cv::Mat& image, const std::string& caption, const std::string& section) {
    write_png(dir_ / file, image);
    entries_.push_back({file, caption, section});
    paths_.push_back(dir_ / file);
  }
  std::vector<fs::path> finish() {
    Json index = Json::array();
    for (const ImageEntry& e : entries_) index.push_back({{"file", e.file}, {"caption", e.caption}, {"section", e.section}});
    std::ofstream(dir_ / "index.json") << index.dump(2) << "\n";
    return paths_;
  }

 private:
  fs::path dir_;
  std::vector<ImageEntry> entries_;
  std::vector<fs::path> paths_;
};

// ---------------------------------------------------------------------------------------
// pcs run images

// Where along the line the samples are: x = x_w + v (t − t_w) from the summary's window (its
// start position and time, and v = evaluation_m over its duration); empty when unknown.
struct LineAxis {
  double start_s = 0, start_m = 0, speed_mps = 0, span_m = 0;
  bool known() const { return speed_mps > 0 && span_m > 0; }
  std::vector<double> position_m(const std::vector<double>& t) const {
    std::vector<double> x(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) x[k] = start_m + speed_mps * (t[k] - start_s);
    return x;
  }
  /// The supports (multiples of span_m) within [x0, x1].
  std::vector<double> supports_m(double x0, double x1) const {
    std::vector<double> s;
    for (double x = std::ceil(x0 / span_m - 1e-9) * span_m; x <= x1 + 1e-9 * span_m; x += span_m) s.push_back(x);
    return s;
  }
};

LineAxis line_axis(const Json& summary) {
  LineAxis a;
  const double t0 = json_number(summary, "window.start_s"), t1 = json_number(summary, "window.end_s");
  const double length = json_number(summary, "window.evaluation_m"), x0 = json_number(summary, "window.start_position_m");
  const double span = json_number(summary, "window.span_m");
  if (!(std::isfinite(t0) && std::isfinite(t1) && std::isfinite(length) && std::isfinite(x0) && std::isfinite(span)) ||
      t1 <= t0)
    return a;
  a.start_s = t0;
  a.start_m = x0;
  a.speed_mps = length / (t1 - t0);
  a.span_m = span;
  return a;
}

// The x axis of a time history: the position along the line with the supports marked when the
// summary says where the window lies, else time.
std::vector<double> history_axis(LinePlot& p, const std::vector<double>& t, const Json& summary) {
  const LineAxis a = line_axis(summary);
  if (!a.known() || t.empty()) {
    p.x_label = "time (s)";
    return t;
  }
  p.x_label = "position along the line (m); dotted: supports every " + number(a.span_m, 4) + " m";
  std::vector<double> x = a.position_m(t);
  for (double xs : a.supports_m(x.front(), x.back()))
    p.reference_lines.push_back({xs, "", cv::Scalar(150, 150, 150), LineDash::kDotted, true});
  return x;
}

cv::Mat contact_force_plot(const CsvTable& ts, const Json& summary, const std::string& title) {
  LinePlot p;
  p.width_px = kTimePlotWidth_px;
  p.height_px = kTimePlotHeight_px;
  p.title = title;
  p.y_label = "contact force (N)";
  const auto x = history_axis(p, ts.column("time_s"), summary);
  p.series.push_back({"raw", x, ts.column("contact_force_N"), cv::Scalar(230, 190, 150), 1.0});
  const double lowpass = json_number(summary, "contact_force_filtered.lowpass_Hz");
  const std::string band = "0–" + number(std::isfinite(lowpass) ? lowpass : 20, 3) + " Hz";
  if (ts.has("contact_force_filtered_N"))
    p.series.push_back({"filtered " + band, x, ts.column("contact_force_filtered_N"), cv::Scalar(150, 60, 20), 2.0});
  p.reference_lines.push_back({kEn50367MaxContactForce_N, "F_max = 350 N (EN 50367)", cv::Scalar(40, 40, 210)});
  const double target = json_number(summary, "en50367.target_mean_N");
  if (std::isfinite(target))
    p.reference_lines.push_back({target, "target F_m = " + number(target, 4) + " N", cv::Scalar(40, 150, 40)});
  // The σ band of the filtered force (the one EN 50367 judges): F_m ± σ and F_m ± 3σ.
  const double mean = json_number(summary, "contact_force_filtered.mean_N");
  const double sigma = json_number(summary, "contact_force_filtered.std_N");
  if (std::isfinite(mean) && std::isfinite(sigma)) {
    p.reference_lines.push_back({mean + sigma, "F_m ± σ (" + band + ")", cv::Scalar(80, 80, 80), LineDash::kDotted});
    p.reference_lines.push_back({mean - sigma, "", cv::Scalar(80, 80, 80), LineDash::kDotted});
    p.reference_lines.push_back({mean + 3 * sigma, "F_m ± 3σ", cv::Scalar(120, 120, 120), LineDash::kDashed});
    p.reference_lines.push_back({mean - 3 * sigma, "", cv::Scalar(120, 120, 120), LineDash::kDashed});
  }
  p.reference_lines.push_back({0.0, "", cv::Scalar(0, 0, 0), LineDash::kSolid});
  return render_plot(p);
}

struct MarkedFrequency {
  double f_Hz;
  std::string label;
  cv::Scalar colour_bgr{200, 120, 40};
};

// The reference values of a summary key in RUN/comparison.csv ([compare]): one mark per source
// ("paper 14.99 Hz"), none without the file or the column.
std::vector<MarkedFrequency> reference_frequencies(const fs::path& run_dir, const std::string& key) {
  std::vector<MarkedFrequency> out;
  const fs::path file = run_dir / "comparison.csv";
  if (!fs::is_regular_file(file)) return out;
  const CsvTable t = load_csv(file);
  for (const std::string& name : t.names) {
    const auto slash = name.find('/');
    if (slash == std::string::npos || name.substr(slash + 1) != key) continue;
    const std::string source = name.substr(0, slash);
    if (source == "ours" || source.find("deviation") != std::string::npos || t.column(name).empty()) continue;
    const double f = t.column(name).front();
    out.push_back({f, source + " " + number(f, 4) + " Hz", cv::Scalar(160, 40, 160)});
  }
  return out;
}

cv::Mat psd_plot(const std::vector<double>& t, const std::vector<double>& x, const std::string& title,
                 const std::string& unit_sq, double dominant_Hz, const std::string& label,
                 double max_frequency_Hz = kSpectrumMaxFrequency_Hz, const std::vector<MarkedFrequency>& marks = {}) {
  const double dt = median_step(t);
  const double fs_Hz = 1.0 / dt;
  // Two Hann segments of 2/3 of the record, overlapping by half, cover it whole: a resolution of
  // 1.5 / T (0.26 Hz for 8 spans of 60 m at 250 km/h), fine enough to part the span passing
  // from its neighbours, with two averages. (Powers of two up to half the record, before,
  // gave 0.5 Hz there.) The FFT takes any length.
  const int segment = std::max(16, 2 * int(x.size() / 3));
  panto::Spectrum s = welch_psd(x, fs_Hz, segment);
  LinePlot p;
  p.width_px = kTimePlotWidth_px;
  p.height_px = kTimePlotHeight_px;
  p.title = title + " — resolution " + number(s.frequency_Hz.size() > 1 ? s.frequency_Hz[1] - s.frequency_Hz[0] : 0, 2) +
            " Hz";
  p.x_label = "frequency (Hz)";
  p.y_label = "PSD (" + unit_sq + "/Hz)";
  p.log_y = true;
  p.legend = false;
  const double f_hi = std::min(max_frequency_Hz, 0.5 * fs_Hz);
  std::vector<double> f, v;
  double best = -1, f_best = std::nan("");
  for (std::size_t k = 0; k < s.frequency_Hz.size(); ++k) {
    if (s.frequency_Hz[k] > f_hi) break;
    if (s.frequency_Hz[k] <= 0) continue;
    f.push_back(s.frequency_Hz[k]);
    v.push_back(std::max(s.amplitude[k], 1e-300));
    if (s.frequency_Hz[k] >= kSpectrumMinFrequency_Hz && s.amplitude[k] > best) best = s.amplitude[k], f_best = s.frequency_Hz[k];
  }
  if (f.empty()) return {};
  // The log axis reaches down to the spectrum's floor, but no lower than 1e-9 of the peak (nine
  // decades: round-off floors of a noiseless record would squash the peaks).
  double vmax = *std::max_element(v.begin(), v.end());
  p.y_range = std::make_pair(std::max(vmax * 1e-9, *std::min_element(v.begin(), v.end())), vmax * 2);
  for (double& y : v) y = std::max(y, p.y_range->first);
  p.x_range = std::make_pair(0.0, f_hi);
  p.series.push_back({label, f, v, palette_bgr(0), 2.0});
  for (std::size_t k = 0; k < marks.size(); ++k)
    if (std::isfinite(marks[k].f_Hz) && marks[k].f_Hz > 0 && marks[k].f_Hz <= f_hi)
      p.reference_lines.push_back({marks[k].f_Hz, marks[k].label, k == 0 ? cv::Scalar(40, 150, 40) : marks[k].colour_bgr,
                                   LineDash::kDotted, true});
  if (!std::isfinite(dominant_Hz)) dominant_Hz = f_best;
  if (std::isfinite(dominant_Hz) && dominant_Hz > 0 && dominant_Hz <= f_hi) {
    p.reference_lines.push_back({dominant_Hz, "dominant f = " + number(dominant_Hz, 3) + " Hz", cv::Scalar(40, 40, 210),
                                 LineDash::kDashed, true});
  }
  return render_plot(p);
}

// "pan_head" → "pan head": the preset's mass names as the legends show them.
std::string pretty_mass(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

std::vector<std::string> mass_names(const CsvTable& ts) {
  std::vector<std::string> names;
  for (const std::string& n : ts.names)
    if (n.size() > 4 && n.rfind("x_", 0) == 0 && n.compare(n.size() - 2, 2, "_m") == 0) names.push_back(n.substr(2, n.size() - 4));
  return names;
}

void render_pcs(const Run& run, ImageWriter& out) {
  const CsvTable ts = load_csv(run.dir / "timeseries" / "pcs.csv");
  for (const char* required : {"time_s", "contact_force_N"})
    if (!ts.has(required)) fail(run.dir / "timeseries" / "pcs.csv", std::string("column ") + required + " missing");
  const auto& t = ts.column("time_s");
  out.add("contact_force.png", contact_force_plot(ts, run.summary, "Contact force — " + run.case_name),
          "Contact force, raw and 0–20 Hz filtered, along the evaluated stretch of line (dotted verticals: the "
          "supports), with the EN 50367 maximum (350 N), the target mean and the filtered force's F_m ± σ and ± 3σ.",
          "pcs");

  const std::vector<std::string> masses = mass_names(ts);
  if (!masses.empty()) {
    LinePlot p;
    p.width_px = kTimePlotWidth_px;
    p.height_px = kTimePlotHeight_px;
    p.title = "Displacements of the pantograph masses";
    p.y_label = "vertical displacement (mm)";
    const auto x = history_axis(p, t, run.summary);
    for (const std::string& m : masses) p.series.push_back(make_series(pretty_mass(m), x, scaled(ts.column("x_" + m + "_m"), 1000.0)));
    out.add("displacements.png", render_plot(p), "Vertical displacement of each lumped mass from its working position.",
            "pcs");
  }
  if (ts.has("contact_point_height_m") || ts.has("wire_height_m")) {
    LinePlot p;
    p.width_px = kTimePlotWidth_px;
    p.height_px = kTimePlotHeight_px;
    p.title = "Contact wire and contact point height";
    p.y_label = "height (mm)";
    const auto x = history_axis(p, t, run.summary);
    if (ts.has("wire_height_m")) p.series.push_back(make_series("static wire height", x, scaled(ts.column("wire_height_m"), 1000.0)));
    std::string caption = "Height of the contact wire (static shape, Eq. 7) and of the contact point";
    if (ts.has("contact_point_height_m")) {
      const auto y = scaled(ts.column("contact_point_height_m"), 1000.0);
      p.series.push_back(make_series("contact point", x, y));
      // The uplift at each support (steady arm): the contact point where the strip passes it.
      const LineAxis a = line_axis(run.summary);
      if (a.known() && !x.empty()) {
        double sum = 0, hi = -INFINITY;
        int n = 0;
        for (double xs : a.supports_m(x.front(), x.back())) {
          const auto k = std::size_t(std::lower_bound(x.begin(), x.end(), xs) - x.begin());
          if (k >= x.size()) continue;
          p.markers.push_back({x[k], y[k], "", cv::Scalar(0, 0, 200)});
          sum += y[k];
          hi = std::max(hi, y[k]);
          ++n;
        }
        if (n > 0) {
          caption += "; red: the uplift at the supports (mean " + number(sum / n, 3) + " mm, max " + number(hi, 3) + " mm)";
          p.markers.front().label = "uplift at the supports";
        }
      }
    }
    out.add("contact_point.png", render_plot(p), caption + ".", "pcs");
  }
  bool any_aero = false;
  for (const std::string& m : masses) any_aero = any_aero || (ts.has("aero_" + m + "_N") && varies(ts.column("aero_" + m + "_N")));
  if (any_aero) {
    LinePlot p;
    p.width_px = kTimePlotWidth_px;
    p.height_px = kTimePlotHeight_px;
    p.title = "Aerodynamic forces on the masses";
    p.x_label = "time (s)";
    p.y_label = "vertical force (N)";
    for (const std::string& m : masses)
      if (ts.has("aero_" + m + "_N")) p.series.push_back(make_series(pretty_mass(m), t, ts.column("aero_" + m + "_N")));
    out.add("aero_forces.png", render_plot(p), "Vertical aerodynamic force on each mass.", "pcs");
  }
  // The four-bar angles mean something for a model with a frame to pose (the upper frame of
  // Table 1 or of Pombo 2012); the two-mass EN 50318 model has none.
  const bool has_frame = std::find(masses.begin(), masses.end(), "upper_frame") != masses.end();
  if (has_frame && ts.has("lower_arm_angle_deg") && varies(ts.column("lower_arm_angle_deg"))) {
    LinePlot p;
    p.width_px = kTimePlotWidth_px;
    p.height_px = kTimePlotHeight_px;
    p.title = "Arm angles (four-bar kinematics)";
    p.x_label = "time (s)";
    p.y_label = "angle (°)";
    p.series.push_back(make_series("lower arm", t, ts.column("lower_arm_angle_deg")));
    if (ts.has("upper_frame_angle_deg")) p.series.push_back(make_series("upper frame", t, ts.column("upper_frame_angle_deg")));
    out.add("angles.png", render_plot(p), "Lower-arm and upper-frame angles.", "pcs");
  }
  const double f_span = json_number(run.summary, "catenary.span_passing_Hz");
  const double f_drop = json_number(run.summary, "catenary.dropper_passing_Hz");
  const std::vector<MarkedFrequency> marks = {{f_span, "span passing " + number(f_span, 3) + " Hz"},
                                              {f_drop, "dropper passing " + number(f_drop, 3) + " Hz"}};
  const double f_max = std::max(kSpectrumMaxFrequency_Hz, std::isfinite(f_drop) ? 3 * f_drop : 0.0);
  const std::string marked = "; dotted: the span and dropper passing frequencies (v/L_s, v/L1) and the reference "
                             "values of [compare]";
  auto with_references = [&](const std::string& key) {
    std::vector<MarkedFrequency> m = marks;
    for (const auto& r : reference_frequencies(run.dir, key)) m.push_back(r);
    return m;
  };
  if (t.size() >= 64) {
    cv::Mat cf = psd_plot(t, ts.column("contact_force_N"), "Contact force spectrum (Welch PSD)", "N²",
                          json_number(run.summary, "frequencies.contact_force_Hz"), "contact force", f_max,
                          with_references("frequencies.contact_force_Hz"));
    if (!cf.empty())
      out.add("contact_force_psd.png", cf, "Welch PSD of the raw contact force; dashed: dominant frequency" + marked + ".",
              "pcs");
    if (ts.has("contact_point_height_m")) {
      cv::Mat cp = psd_plot(t, scaled(ts.column("contact_point_height_m"), 1000.0), "Contact point spectrum (Welch PSD)",
                            "mm²", json_number(run.summary, "frequencies.contact_point_Hz"), "contact point height", f_max,
                            with_references("frequencies.contact_point_Hz"));
      if (!cp.empty())
        out.add("contact_point_psd.png", cp,
                "Welch PSD of the contact point height; dashed: dominant frequency" + marked + ".", "pcs");
    }
  } else {
    std::cerr << "panto render: warning: spectra: timeseries/pcs.csv has " << t.size()
              << " samples, fewer than the 64 a spectrum needs; none drawn (a shorter run.output_stride or a longer "
                 "window gives more)\n";
  }
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Component forces of a CFD run (timeseries/forces.csv): forces (columns ending in _N or
// _N_per_m, per unit span), force coefficients (Cd, Cl, cd_*, cl_*), and the spectrum of the
// lift coefficient with the shedding frequency marked.
void render_forces(const Run& run, ImageWriter& out) {
  const fs::path path = run.dir / "timeseries" / "forces.csv";
  if (!fs::is_regular_file(path)) return;
  const CsvTable ts = load_csv(path);
  if (!ts.has("time_s")) fail(path, "column time_s missing");
  const auto& t = ts.column("time_s");
  LinePlot forces, coefficients;
  for (LinePlot* p : {&forces, &coefficients}) {
    p->width_px = kTimePlotWidth_px;
    p->height_px = kTimePlotHeight_px;
    p->x_label = "time (s)";
    p->y_range_fraction = 0.99;  // the impulsive start of a CFD run would flatten the rest
  }
  forces.title = "Aerodynamic forces";
  coefficients.title = "Force coefficients";
  coefficients.y_label = "coefficient (1)";
  bool per_span = false;
  std::string lift;
  for (const std::string& n : ts.names) {
    if (ends_with(n, "_N") || ends_with(n, "_N_per_m")) {
      forces.series.push_back(make_series(pretty_name(n), t, ts.column(n)));
      per_span = per_span || ends_with(n, "_N_per_m");
    }
    const bool coefficient = n == "Cd" || n == "Cl" || n.rfind("cd_", 0) == 0 || n.rfind("cl_", 0) == 0;
    if (coefficient) coefficients.series.push_back(make_series(n, t, ts.column(n)));
    if (lift.empty() && (n == "Cl" || n.rfind("cl_", 0) == 0)) lift = n;
  }
  forces.y_label = per_span ? "force per unit span (N/m)" : "force (N)";
  if (!forces.series.empty())
    out.add("forces.png", render_plot(forces), "Aerodynamic force histories (timeseries/forces.csv).", "forces");
  if (!coefficients.series.empty())
    out.add("force_coefficients.png", render_plot(coefficients), "Drag and lift coefficient histories.", "forces");
  if (!lift.empty() && t.size() >= 64) {
    double shedding_Hz = std::nan("");
    if (const Json* forces_json = find(run.summary, "forces"); forces_json && forces_json->is_object())
      for (auto it = forces_json->begin(); it != forces_json->end() && !std::isfinite(shedding_Hz); ++it)
        shedding_Hz = json_number(*it, "shedding_frequency_Hz");
    cv::Mat psd = psd_plot(t, ts.column(lift), "Lift coefficient spectrum (Welch PSD)", "1", shedding_Hz, lift,
                           std::numeric_limits<double>::infinity());
    if (!psd.empty())
      out.add("lift_psd.png", psd, "Welch PSD of the lift coefficient; dashed: shedding frequency.", "forces");
  }
}

// A CFD run coupled to the pantograph (timeseries/pantograph.csv): the contact force, and
// the displacements of the strip and pan-head grids with the strip–pan-head gap.
void render_pantograph(const Run& run, ImageWriter& out) {
  const fs::path path = run.dir / "timeseries" / "pantograph.csv";
  if (!fs::is_regular_file(path)) return;
  const CsvTable ts = load_csv(path);
  for (const char* required : {"time_s", "contact_force_N", "gap_m"})
    if (!ts.has(required)) fail(path, std::string("column ") + required + " missing");
  const auto& t = ts.column("time_s");
  LinePlot force, motion;
  for (LinePlot* p : {&force, &motion}) {
    p->width_px = kTimePlotWidth_px;
    p->height_px = kTimePlotHeight_px;
    p->x_label = "time (s)";
  }
  force.title = "Contact force (CFD-coupled pantograph)";
  force.y_label = "force (N)";
  force.series.push_back(make_series("contact force", t, ts.column("contact_force_N")));
  motion.title = "Strip and pan-head displacements and the strip - pan-head gap";
  motion.y_label = "displacement (mm)";
  auto mm = [](std::vector<double> v) {
    for (double& x : v) x *= 1e3;
    return v;
  };
  for (const std::string& n : ts.names)
    if (n.rfind("y_", 0) == 0 && ends_with(n, "_m"))
      motion.series.push_back(make_series(n.substr(2, n.size() - 4), t, mm(ts.column(n))));  // y_<grid>_m
  motion.series.push_back(make_series("gap", t, mm(ts.column("gap_m"))));
  out.add("pantograph_contact_force.png", render_plot(force), "Contact force of the coupled run (timeseries/pantograph.csv).",
          "pantograph");
  out.add("pantograph_gap.png", render_plot(motion),
          "Displacements of the strip and pan-head grids from where they stood when the coupling started, and the "
          "strip - pan-head gap (the strip minus the pan head).",
          "pantograph");
}

// The wall of a body-fitted block: a closed grid line (i = 0 ≡ i = ni−1 nodes coincide, as in
// an O-grid) at j = 0 or j = nj−1, whichever is shorter.
std::optional<Polygon2D> body_outline(const Block2D& b) {
  const Eigen::Vector2d first(b.x_m[b.node(0, 0)], b.y_m[b.node(0, 0)]);
  const Eigen::Vector2d last(b.x_m[b.node(b.ni - 1, 0)], b.y_m[b.node(b.ni - 1, 0)]);
  double size = 0;
  for (int i = 1; i < b.ni; ++i)
    size += std::hypot(b.x_m[b.node(i, 0)] - b.x_m[b.node(i - 1, 0)], b.y_m[b.node(i, 0)] - b.y_m[b.node(i - 1, 0)]);
  if ((first - last).norm() > 1e-6 * size) return std::nullopt;
  auto ring = [&](int j) {
    Polygon2D p;
    for (int i = 0; i < b.ni - 1; ++i) p.points_m.emplace_back(b.x_m[b.node(i, j)], b.y_m[b.node(i, j)]);
    return p;
  };
  auto perimeter = [](const Polygon2D& p) {
    double s = 0;
    for (std::size_t k = 0; k < p.points_m.size(); ++k) s += (p.points_m[(k + 1) % p.points_m.size()] - p.points_m[k]).norm();
    return s;
  };
  Polygon2D inner = ring(0), outer = ring(b.nj - 1);
  return perimeter(inner) < perimeter(outer) ? inner : outer;
}

// The last field snapshot of a hifi run: speed with streamlines, vorticity with Q iso-lines,
// kinematic pressure; zoomed on the body when the grid has one.
void render_fields(const Run& run, ImageWriter& out) {
  const fs::path pvd = run.dir / "fields" / "fields.pvd";
  std::optional<fs::path> vts;
  if (fs::is_regular_file(pvd)) {
    vts = last_pvd_dataset(pvd);
  } else if (fs::is_directory(run.dir / "fields")) {
    for (const auto& e : fs::directory_iterator(run.dir / "fields"))
      if (e.path().extension() == ".vts" && (!vts || e.path() > *vts)) vts = e.path();
  }
  if (!vts) return;
  Grid2D grid;
  grid.blocks.push_back(read_vts_block(*vts));
  Block2D& b = grid.blocks[0];
  if (!b.has("u_mps") || !b.has("v_mps")) return;
  // Speed on cells (or nodes) as written; ω and Q from the file when present, else derived.
  if (!b.has("vorticity_1ps") || !b.has("q_criterion_1ps2")) {
    add_derived_fields(b);
  } else {
    const Field2D& u = b.field("u_mps");
    const Field2D& v = b.field("v_mps");
    Field2D speed{"velocity_magnitude_mps", u.location, std::vector<double>(u.values.size())};
    for (std::size_t k = 0; k < speed.values.size(); ++k) speed.values[k] = std::hypot(u.values[k], v.values[k]);
    b.set_field(std::move(speed));
  }
  const Eigen::Vector4d bounds = grid.bounds_m();
  Eigen::Vector4d view = bounds;
  const std::optional<Polygon2D> body = body_outline(b);
  if (body) {
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const auto& p : body->points_m) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double d = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    const Eigen::Vector2d c = 0.5 * (lo + hi);
    // Body-relative window: 4 sizes upstream and across, 12 downstream (the wake).
    view = Eigen::Vector4d(std::max(bounds[0], c.x() - 4 * d), std::max(bounds[1], c.y() - 4 * d),
                           std::min(bounds[2], c.x() + 12 * d), std::min(bounds[3], c.y() + 4 * d));
  }
  std::unique_ptr<GlContext> gl = make_gl_context();
  FieldFigureOptions base;
  base.width_px = 1600;
  base.height_px = 900;
  base.fit_height = true;
  base.view_m = view;
  if (body) base.bodies = {*body};
  const std::string when = " — " + vts->filename().string();
  {
    FieldFigureOptions o = base;
    o.title = "Velocity magnitude and streamlines" + when;
    o.field = "velocity_magnitude_mps";
    o.iso_levels = std::vector<double>{};
    o.streamline_seeds_m = seeds_on_line({view[0] + 0.01 * (view[2] - view[0]), view[1] + 0.02 * (view[3] - view[1])},
                                         {view[0] + 0.01 * (view[2] - view[0]), view[3] - 0.02 * (view[3] - view[1])}, 40);
    out.add("field_velocity.png", render_field_figure(*gl, grid, o),
            "Velocity magnitude with streamlines seeded upstream, last snapshot (" + vts->filename().string() + ").",
            "fields");
  }
  {
    FieldFigureOptions o = base;
    o.title = "Vorticity and Q-criterion iso-lines" + when;
    o.field = "vorticity_1ps";
    // the thin wall layers hold vorticity far above the wake's: clip the colour range so the
    // shed vortices show
    o.range_percentile = 0.95;
    out.add("field_vorticity.png", render_field_figure(*gl, grid, o),
            "Vorticity with Q iso-lines at 2, 10 and 30 % of the largest Q, last snapshot.", "fields");
  }
  if (b.has("p_m2ps2")) {
    FieldFigureOptions o = base;
    o.title = "Kinematic pressure" + when;
    o.field = "p_m2ps2";
    o.iso_levels = std::vector<double>{};
    out.add("field_pressure.png", render_field_figure(*gl, grid, o), "Kinematic pressure p/ρ, last snapshot.",
            "fields");
  }
}

// ---------------------------------------------------------------------------------------
// sweep images

struct SweepInfo {
  CsvTable table;
  std::vector<std::string> parameters, statistics;
  std::optional<std::size_t> optimum;  // row; only when the case asked for one and a point passed
  std::string objective;               // the statistic minimised ([sweep] optimum)
  bool optimum_asked = false;
};

// A sweep statistic as a reader says it: "contact_force_filtered.std_N" → "σ of the contact
// force, 0–20 Hz (N)"; unknown keys fall back to pretty_name.
std::string statistic_name(const std::string& key) {
  static const std::map<std::string, std::string> kQuantity = {
      {"mean_N", "mean F_m"}, {"std_N", "standard deviation σ"}, {"max_N", "maximum F_max"},
      {"min_N", "minimum F_min"}, {"range_N", "range F_max − F_min"}, {"stat_max_N", "statistical maximum F_m + 3σ"},
      {"stat_min_N", "statistical minimum F_m − 3σ"}, {"loss_of_contact_percent", "loss of contact"},
      {"longest_loss_ms", "longest loss of contact"}, {"target_mean_N", "EN 50367 target mean"}};
  static const std::map<std::string, std::string> kUnit = {{"N", "N"}, {"percent", "%"}, {"ms", "ms"}};
  const auto dot = key.find('.');
  if (dot == std::string::npos) return pretty_name(key);
  const std::string group = key.substr(0, dot), leaf = key.substr(dot + 1);
  std::string which;
  if (group == "contact_force") which = "contact force, raw";
  else if (group == "contact_force_filtered") which = "contact force, 0–20 Hz";
  else if (group == "en50367") which = "";
  else if (key == "uplift.max_mm") return "highest contact-point uplift (mm)";
  else if (key == "contact_point.amplitude_mm") return "contact-point amplitude (mm)";
  else if (key == "frequencies.contact_force_Hz") return "dominant frequency of the contact force (Hz)";
  else if (key == "frequencies.contact_point_Hz") return "dominant frequency of the contact point (Hz)";
  else return pretty_name(key);
  const auto q = kQuantity.find(leaf);
  if (q == kQuantity.end()) return pretty_name(key);
  const std::string unit = leaf.substr(leaf.rfind('_') + 1);
  const auto u = kUnit.find(unit);
  return q->second + (which.empty() ? "" : " of the " + which) + (u == kUnit.end() ? "" : " (" + u->second + ")");
}

std::string parameter_name(const std::string& p) {
  if (p == "speed_kmh") return "train speed (km/h)";
  if (p == "pan_head_mass_kg") return "pan-head mass (kg)";
  if (p == "pan_head_stiffness_N_per_m") return "pan-head spring (N/m)";
  return pretty_name(p);
}

SweepInfo read_sweep(const Run& run) {
  SweepInfo s;
  s.table = load_csv(run.dir / "sweep.csv");
  const Json* params = find(run.summary, "parameters");
  if (params && params->is_object())
    for (auto it = params->begin(); it != params->end(); ++it)
      if (s.table.has(it.key())) s.parameters.push_back(it.key());
  if (s.parameters.empty())  // columns before the first statistic ("group.name_unit")
    for (const std::string& n : s.table.names) {
      if (n == "point") continue;
      if (n.find('.') != std::string::npos) break;
      s.parameters.push_back(n);
    }
  for (const std::string& n : s.table.names)
    if (n != "point" && n != "en50367.pass" && n != "ok" && n != "en50367.target_mean_N" &&
        std::find(s.parameters.begin(), s.parameters.end(), n) == s.parameters.end() && varies(s.table.column(n)))
      s.statistics.push_back(n);
  // The optimum is the sweep's own (app/run_case.cpp): only when the case asked for one
  // ([sweep] optimum), only among the points that pass EN 50367.
  if (const Json* o = find(run.summary, "optimum"); o && o->is_object()) {
    s.optimum_asked = true;
    s.objective = o->value("of", std::string());
    const Json* point = find(*o, "point");
    if (point && point->is_number_integer() && s.table.has("point")) {
      const auto& pts = s.table.column("point");
      for (std::size_t r = 0; r < pts.size(); ++r)
        if (std::lround(pts[r]) == point->get<long>()) s.optimum = r;
    }
  }
  return s;
}

std::string file_stem(const std::string& name) {
  std::string f = name;
  for (char& c : f)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return f;
}

// A y range that does not make noise look like a trend: non-negative quantities from 0, the
// others over at least ±10 % of their largest magnitude.
std::pair<double, double> honest_range(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!std::isfinite(lo)) return {0, 1};
  if (lo >= 0) return {0, hi > 0 ? 1.15 * hi : 1};
  const double m = std::max(std::abs(lo), std::abs(hi));
  const double pad = std::max(0.1 * m, 0.1 * (hi - lo));
  return {lo - pad, hi + pad};
}

// F_m, σ, F_m ± 3σ, F_max, F_min of the 0–20 Hz force (the one EN 50367 judges) against one
// swept parameter, with the EN limits: the target 0.00097 v² + 70 (or the set target), 0.3 F_m
// for σ, 350 N for F_max, 0 for F_min.
cv::Mat sweep_en_chart(const SweepInfo& s, const std::string& param, const std::vector<std::size_t>& order, bool lines) {
  LinePlot p;
  p.width_px = 1200;
  p.height_px = 640;
  p.title = "Contact force (0–20 Hz) against " + parameter_name(param) + ", with the EN 50367 limits";
  p.x_label = parameter_name(param);
  p.y_label = "contact force (N)";
  const std::string g = s.table.has("contact_force_filtered.mean_N") ? "contact_force_filtered." : "contact_force.";
  auto col = [&](const std::string& key) -> const std::vector<double>* {
    return s.table.has(key) ? &s.table.column(key) : nullptr;
  };
  const auto* mean = col(g + "mean_N");
  const auto* sd = col(g + "std_N");
  if (!mean || !sd) return {};
  const auto& x = s.table.column(param);
  auto series = [&](const std::string& label, auto value, cv::Scalar colour, LineDash dash, double width) {
    PlotSeries ps;
    ps.label = label;
    ps.colour_bgr = colour;
    ps.dash = dash;
    ps.width_px = lines ? width : 0.0;
    ps.markers = true;
    for (std::size_t k : order) {
      const double y = value(k);
      if (!std::isfinite(y)) continue;
      ps.x.push_back(x[k]);
      ps.y.push_back(y);
    }
    p.series.push_back(ps);
  };
  const cv::Scalar blue(180, 90, 30), grey(110, 110, 110), red(40, 40, 210), green(40, 150, 40), orange(30, 130, 230);
  series("F_m", [&](std::size_t k) { return (*mean)[k]; }, blue, LineDash::kSolid, 2.5);
  series("F_m ± 3σ", [&](std::size_t k) { return (*mean)[k] + 3 * (*sd)[k]; }, grey, LineDash::kDashed, 1.5);
  series("", [&](std::size_t k) { return (*mean)[k] - 3 * (*sd)[k]; }, grey, LineDash::kDashed, 1.5);
  if (const auto* mx = col(g + "max_N")) series("F_max", [&](std::size_t k) { return (*mx)[k]; }, red, LineDash::kSolid, 1.5);
  if (const auto* mn = col(g + "min_N")) series("F_min", [&](std::size_t k) { return (*mn)[k]; }, orange, LineDash::kSolid, 1.5);
  series("σ", [&](std::size_t k) { return (*sd)[k]; }, cv::Scalar(150, 60, 150), LineDash::kSolid, 2.0);
  // the limits
  series("limit σ < 0.3 F_m", [&](std::size_t k) { return 0.3 * (*mean)[k]; }, cv::Scalar(150, 60, 150), LineDash::kDotted, 1.5);
  if (const auto* target = col("en50367.target_mean_N"))
    series("target F_m (0.00097 v² + 70)", [&](std::size_t k) { return (*target)[k]; }, green, LineDash::kDotted, 2.0);
  p.reference_lines.push_back({kEn50367MaxContactForce_N, "F_max < 350 N", red});
  p.reference_lines.push_back({0.0, "F_min > 0", cv::Scalar(0, 0, 0), LineDash::kDotted});
  double hi = kEn50367MaxContactForce_N;
  for (const auto& ps : p.series)
    for (double y : ps.y) hi = std::max(hi, y);
  double lo = 0;
  for (const auto& ps : p.series)
    for (double y : ps.y) lo = std::min(lo, y);
  p.y_range = std::make_pair(lo < 0 ? lo - 0.05 * (hi - lo) : 0.0, 1.08 * hi);
  if (s.optimum) p.markers.push_back({x[*s.optimum], (*mean)[*s.optimum], "optimum", cv::Scalar(0, 0, 200)});
  return render_plot(p);
}

void render_sweep(const Run& run, ImageWriter& out) {
  const SweepInfo s = read_sweep(run);
  if (s.parameters.empty()) fail(run.dir / "sweep.csv", "no swept parameter column found");
  const std::string opt_label =
      s.optimum ? "optimum" : "";
  const std::string opt_caption = s.optimum ? "; marked: the optimum (smallest " + statistic_name(s.objective) +
                                                  " among the points that pass EN 50367)"
                                            : "";
  // The EN chart first: one per swept parameter.
  for (const std::string& param : s.parameters) {
    const auto& x = s.table.column(param);
    std::vector<std::size_t> order(x.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    cv::Mat chart = sweep_en_chart(s, param, order, s.parameters.size() == 1);
    if (chart.empty()) continue;
    const std::string suffix = s.parameters.size() > 1 ? "_vs_" + file_stem(param) : "";
    out.add("sweep_en50367" + suffix + ".png", chart,
            "F_m, σ, F_m ± 3σ, F_max and F_min of the 0–20 Hz contact force against " + parameter_name(param) +
                ", with the EN 50367 limits: the target mean, σ < 0.3 F_m, F_max < 350 N, F_min > 0" + opt_caption + ".",
            "sweep");
  }
  if (s.parameters.size() == 2) {
    const auto& px = s.table.column(s.parameters[0]);
    const auto& py = s.table.column(s.parameters[1]);
    std::vector<double> xs(px.begin(), px.end()), ys(py.begin(), py.end());
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    // a statistic on the map's cells (NaN where no point lies); EN 50367's limits are drawn as
    // boundaries on every map where the sweep has their statistic
    auto on_cells = [&](const std::string& stat) {
      std::vector<double> cells(xs.size() * ys.size(), std::nan(""));
      if (!s.table.has(stat)) return cells;
      const auto& v = s.table.column(stat);
      for (std::size_t r = 0; r < v.size(); ++r) {
        const auto i = std::size_t(std::lower_bound(xs.begin(), xs.end(), px[r]) - xs.begin());
        const auto j = std::size_t(std::lower_bound(ys.begin(), ys.end(), py[r]) - ys.begin());
        cells[i + xs.size() * j] = v[r];
      }
      return cells;
    };
    std::vector<HeatMapContour> limits;
    const struct { const char* stat; double level; const char* label; } en[] = {
        {"contact_force_filtered.max_N", 350.0, "F_max = 350 N"},
        {"contact_force_filtered.stat_min_N", 0.0, "F_m - 3σ = 0"},
        {"contact_point.amplitude_mm", 80.0, "amplitude = 80 mm"}};
    for (const auto& e : en)
      if (s.table.has(e.stat)) limits.push_back({on_cells(e.stat), e.level, e.label, cv::Scalar(30, 30, 200)});
    for (const std::string& stat : s.statistics) {
      HeatMap m;
      m.contours = limits;
      m.title = statistic_name(stat);
      m.x_label = parameter_name(s.parameters[0]);
      m.y_label = parameter_name(s.parameters[1]);
      m.colour_label = statistic_name(stat);
      m.x = xs;
      m.y = ys;
      m.values = on_cells(stat);
      if (s.optimum) m.optimum = PlotMarker{px[*s.optimum], py[*s.optimum], opt_label, cv::Scalar(0, 0, 200)};
      out.add("sweep_" + file_stem(stat) + ".png", render_heat_map(m),
              statistic_name(stat) + " over " + parameter_name(s.parameters[0]) + " × " + parameter_name(s.parameters[1]) +
                  "; red lines: the EN 50367 limits F_max = 350 N, F_m − 3σ = 0 and amplitude = 80 mm where the map "
                  "crosses them" + opt_caption + ".",
              "sweep");
    }
  } else {
    for (const std::string& param : s.parameters) {
      // Points sorted by this parameter so the line joins neighbours.
      const auto& x = s.table.column(param);
      std::vector<std::size_t> order(x.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
      for (const std::string& stat : s.statistics) {
        LinePlot p;
        p.width_px = 1200;
        p.height_px = 560;
        p.title = statistic_name(stat) + " against " + parameter_name(param);
        p.x_label = parameter_name(param);
        p.y_label = statistic_name(stat);
        p.legend = false;
        PlotSeries series;
        series.markers = true;
        for (std::size_t k : order) {
          series.x.push_back(x[k]);
          series.y.push_back(s.table.column(stat)[k]);
        }
        if (s.parameters.size() > 1) series.width_px = 0.0;
        p.y_range = honest_range(series.y);
        p.series.push_back(series);
        if (s.optimum) p.markers.push_back({x[*s.optimum], s.table.column(stat)[*s.optimum], opt_label});
        if (stat == "contact_force.max_N" || stat == "contact_force_filtered.max_N") {
          p.reference_lines.push_back({kEn50367MaxContactForce_N, "F_max < 350 N (EN 50367)", cv::Scalar(40, 40, 210)});
          p.y_range->second = std::max(p.y_range->second, 1.1 * kEn50367MaxContactForce_N);
        }
        const std::string suffix = s.parameters.size() > 1 ? "_vs_" + file_stem(param) : "";
        out.add("sweep_" + file_stem(stat) + suffix + ".png", render_plot(p),
                statistic_name(stat) + " against " + parameter_name(param) + opt_caption + ".", "sweep");
      }
    }
  }
  if (s.optimum) {
    const long point = s.table.has("point") ? std::lround(s.table.column("point")[*s.optimum]) : long(*s.optimum);
    char name[16];
    std::snprintf(name, sizeof name, "%03ld", point);
    const fs::path point_dir = run.dir / "points" / name;
    if (fs::is_regular_file(point_dir / "timeseries" / "pcs.csv") && fs::is_regular_file(point_dir / "summary.json")) {
      const Run pr = open_run(point_dir);
      const CsvTable ts = load_csv(point_dir / "timeseries" / "pcs.csv");
      out.add("optimum_contact_force.png",
              contact_force_plot(ts, pr.summary, "Contact force at the optimum (point " + std::string(name) + ")"),
              "Contact force history of the optimum point, with the EN 50367 limits.", "sweep");
    }
  }
}

// ---------------------------------------------------------------------------------------
// report tables

// EN 50367 as the standards show it: judged on the 0–lowpass_Hz force (EN 50317/50318), the
// raw force's values and verdicts beside them, each limit with its value.
void en_table(HtmlReport& r, const Json& summary) {
  const Json* en = find(summary, "en50367");
  if (!en || !en->is_object()) return;
  const Json* en_raw = find(*en, "raw");
  const double lowpass = json_number(summary, "contact_force_filtered.lowpass_Hz");
  const std::string band = "0–" + number(std::isfinite(lowpass) ? lowpass : 20, 3) + " Hz";
  r.heading("EN 50367 acceptance (judged on the " + band + " force)");
  auto verdict = [](const Json* o, const char* key) {
    const Json* v = o ? find(*o, key) : nullptr;
    return std::string(v && v->is_boolean() ? (v->get<bool>() ? "PASS" : "FAIL") : "–");
  };
  auto both = [&](const char* key) { return std::vector<std::string>{verdict(en, key), verdict(en_raw, key)}; };
  auto value = [&](const char* key) {
    return std::vector<std::string>{number(json_number(summary, std::string("contact_force_filtered.") + key)),
                                    number(json_number(summary, std::string("contact_force.") + key))};
  };
  auto row = [](std::string label, std::vector<std::string> v, std::string limit, std::vector<std::string> verdicts) {
    std::vector<std::string> out = {std::move(label), v[0], v[1], std::move(limit), verdicts[0], verdicts[1]};
    return out;
  };
  const std::vector<std::string> none = {"", ""};
  const double target = json_number(*en, "target_mean_N");
  double tol = json_number(*en, "mean_tolerance_N");
  if (!std::isfinite(tol)) tol = 0.1 * target;
  const double amp = json_number(summary, "contact_point.amplitude_mm");
  std::vector<std::vector<std::string>> rows = {
      row("mean contact force F_m (N)", value("mean_N"), number(target) + " ± " + number(tol), both("mean_ok")),
      row("standard deviation σ (N)", value("std_N"),
          "< 0.3 F_m = " + number(json_number(*en, "std_limit_N")) + " / " +
              number(en_raw ? json_number(*en_raw, "std_limit_N") : std::nan("")),
          both("std_ok")),
      row("maximum F_max (N)", value("max_N"), "< 350", both("max_ok")),
      row("minimum F_min (N)", value("min_N"), "", none),
      row("statistical maximum F_m + 3σ (N)", value("stat_max_N"), "", none),
      row("statistical minimum F_m − 3σ (N)", value("stat_min_N"), "> 0 (shown, not judged)", none),
      row("loss of contact (%)", value("loss_of_contact_percent"), "", none),
      row("contact point amplitude (mm)", {number(amp), ""}, "< 80", {verdict(en, "amplitude_ok"), verdict(en_raw, "amplitude_ok")}),
      row("overall", none, "", both("pass"))};
  r.table({"criterion", band, "raw", "limit", "verdict " + band, "verdict raw"}, rows);
  const double spans = json_number(summary, "window.spans");
  if (std::isfinite(spans))
    r.paragraph("Over " + number(spans, 3) + " spans of " + number(json_number(summary, "window.span_m"), 4) + " m (" +
                number(json_number(summary, "window.evaluation_m"), 5) + " m of line from " +
                number(json_number(summary, "window.start_position_m"), 5) + " m); the target mean is " +
                "statistics.target_mean_force_N (0.00097 v² + 70 unless the case sets it), its tolerance ±10 %.");
}

void warnings_list(HtmlReport& r, const Json& summary) {
  const Json* w = find(summary, "warnings");
  if (!w || !w->is_array() || w->empty()) return;
  r.heading("Warnings");
  std::vector<std::vector<std::string>> rows;
  for (const Json& x : *w) {
    const std::string text = x.is_string() ? x.get<std::string>() : x.dump();
    const auto colon = text.find(": ");
    rows.push_back({colon == std::string::npos ? "" : text.substr(0, colon),
                    colon == std::string::npos ? text : text.substr(colon + 2)});
  }
  r.table({"code", "warning"}, rows);
}

// The lumped pantograph: each mass with its spring and damper to the one below, then the
// undamped modes, free and pressed on the wire's mean stiffness, with their shapes.
void pantograph_table(HtmlReport& r, const Json& summary) {
  const Json* p = find(summary, "pantograph_model");
  if (!p || !p->is_object() || !p->contains("names")) return;
  r.heading("Pantograph (lumped model)");
  const auto names = (*p)["names"].get<std::vector<std::string>>();
  const auto m = (*p)["masses_kg"].get<std::vector<double>>();
  const auto k = (*p)["stiffness_N_per_m"].get<std::vector<double>>();
  const auto c = (*p)["damping_Ns_per_m"].get<std::vector<double>>();
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < names.size(); ++i)
    rows.push_back({std::to_string(i), pretty_mass(names[i]), number(m[i], 5), number(k[i], 6), number(c[i], 5),
                    i == 0 ? "roof" : pretty_mass(names[i - 1])});
  r.table({"#", "mass", "m (kg)", "K (N/m)", "c (N·s/m)", "spring and damper to"}, rows);
  std::vector<std::vector<std::string>> modes;
  std::vector<std::string> head = {"mode", "free f (Hz)", "on the wire f (Hz)"};
  for (const auto& n : names) head.push_back("shape on the wire: " + pretty_mass(n));
  const Json& free = (*p)["modes_free"];
  const Json& wire = (*p)["modes_on_wire"];
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<std::string> row = {std::to_string(i + 1), number(free["frequencies_Hz"][i].get<double>(), 4),
                                    number(wire["frequencies_Hz"][i].get<double>(), 4)};
    for (std::size_t j = 0; j < names.size(); ++j) row.push_back(number(wire["shapes"][i][j].get<double>(), 3));
    modes.push_back(row);
  }
  r.table(head, modes);
  r.paragraph("Undamped modes of the chain, free and with the top mass on a spring of the catenary's mean stiffness " +
              number(wire["contact_stiffness_N_per_m"].get<double>(), 5) + " N/m; shapes bottom to top, largest " +
              "component +1. Static uplift " + number(json_number(*p, "static_uplift_N"), 5) + " N.");
}

void contact_force_table(HtmlReport& r, const Json& summary) {
  const Json* raw = find(summary, "contact_force");
  if (!raw || !raw->is_object()) return;
  const Json* filt = find(summary, "contact_force_filtered");
  r.heading("Contact force statistics");
  std::vector<std::vector<std::string>> rows;
  for (auto it = raw->begin(); it != raw->end(); ++it) {
    std::vector<std::string> row = {pretty_name(it.key()), json_cell(*it)};
    const Json* f = filt && filt->is_object() && filt->contains(it.key()) ? &(*filt)[it.key()] : nullptr;
    row.push_back(f ? json_cell(*f) : "–");
    rows.push_back(row);
  }
  r.table({"statistic", "raw", "filtered 0–20 Hz"}, rows);
}

void flat_rows(const Json& j, const std::string& prefix, std::vector<std::vector<std::string>>& rows) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flat_rows(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), rows);
  } else if (j.is_array() && j.size() > 12) {
    rows.push_back({prefix, std::to_string(j.size()) + " values"});
  } else {
    rows.push_back({prefix, json_cell(j)});
  }
}

void json_table(HtmlReport& r, const Json& summary, const std::string& key, const std::string& title) {
  const Json* j = find(summary, key);
  if (!j || (j->is_object() && j->empty())) return;
  std::vector<std::vector<std::string>> rows;
  flat_rows(*j, "", rows);
  r.heading(title);
  r.table({"quantity", "value"}, rows);
}

void csv_table(HtmlReport& r, const CsvTable& t, std::optional<std::size_t> highlight, std::size_t max_rows = 400) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> cls;
  for (std::size_t i = 0; i < std::min(t.rows(), max_rows); ++i) {
    std::vector<std::string> row;
    for (std::size_t c = 0; c < t.names.size(); ++c) row.push_back(number(t.columns[c][i], 5));
    rows.push_back(row);
    cls.push_back(highlight && *highlight == i ? "highlight" : "");
  }
  r.table(t.names, rows, cls);
  if (t.rows() > max_rows) r.paragraph("(" + std::to_string(t.rows() - max_rows) + " more rows in the CSV file)");
}

std::string timestamp_utc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return buf;
}

}  // namespace

std::vector<fs::path> render_run(const fs::path& run_dir) {
  const Run run = open_run(run_dir);
  ImageWriter out(run_dir / "images");
  if (run.kind == "pcs") {
    render_pcs(run, out);
  } else if (run.kind == "sweep") {
    render_sweep(run, out);
  } else if (run.kind == "hifi") {
    render_fields(run, out);
    render_forces(run, out);
    render_pantograph(run, out);
    if (fs::is_regular_file(run_dir / "timeseries" / "pcs.csv")) render_pcs(run, out);
  } else {
    fail(run_dir / "summary.json", "kind = \"" + run.kind + "\": expected \"pcs\", \"sweep\" or \"hifi\"");
  }
  return out.finish();
}

fs::path write_report(const fs::path& run_dir) {
  const Run run = open_run(run_dir);
  const fs::path index_path = run_dir / "images" / "index.json";
  if (!fs::is_regular_file(index_path)) render_run(run_dir);
  Json index;
  try {
    std::ifstream in(index_path);
    index = Json::parse(in);
  } catch (const std::exception& e) {
    fail(index_path, std::string("invalid JSON: ") + e.what());
  }

  HtmlReport r("panto " + run.kind + " run — " + run.case_name);
  r.paragraph("Run directory: " + fs::absolute(run_dir).lexically_normal().string() + " · report written " +
              timestamp_utc());
  if (run.kind == "pcs" || run.kind == "hifi") {
    warnings_list(r, run.summary);
    json_table(r, run.summary, "forces", "Aerodynamic forces");
    en_table(r, run.summary);
    contact_force_table(r, run.summary);
    pantograph_table(r, run.summary);
    json_table(r, run.summary, "comparison", "Comparison with reference values");
    std::vector<std::vector<std::string>> rows;
    for (const char* key : {"uplift", "contact_point", "frequencies", "accelerations", "parameters", "timing"}) {
      const Json* j = find(run.summary, key);
      if (j && !(j->is_object() && j->empty())) flat_rows(*j, key, rows);
    }
    if (!rows.empty()) {
      r.heading("Other results");
      r.table({"quantity", "value"}, rows);
    }
  } else if (run.kind == "sweep") {
    const SweepInfo s = read_sweep(run);
    r.heading("Sweep");
    std::string params;
    for (const std::string& p : s.parameters) params += (params.empty() ? "" : ", ") + p;
    r.paragraph(std::to_string(s.table.rows()) + " points over " + params + ".");
    if (s.optimum) {
      std::string where;
      for (const std::string& p : s.parameters) where += " " + parameter_name(p) + " = " + number(s.table.column(p)[*s.optimum], 5);
      r.paragraph("Optimum (smallest " + statistic_name(s.objective) + " among the points that pass EN 50367):" + where +
                  ", " + number(s.table.column(s.objective)[*s.optimum], 5) + ".");
    } else if (s.optimum_asked) {
      r.paragraph("No point passes EN 50367: no optimum of " + statistic_name(s.objective) + " is named.");
    }
    csv_table(r, s.table, s.optimum);
    json_table(r, run.summary, "comparison", "Comparison with reference values");
    if (fs::is_regular_file(run_dir / "comparison.csv")) {
      r.heading("Reference comparison per point (comparison.csv)");
      csv_table(r, load_csv(run_dir / "comparison.csv"), std::nullopt);
    }
  }
  std::string section;
  r.heading("Figures");
  for (const Json& e : index) {
    const fs::path png = run_dir / "images" / e.value("file", std::string());
    if (!fs::is_regular_file(png)) fail(png.parent_path(), png.filename().string() + " listed in index.json but missing");
    r.image(png_data_uri(png), e.value("caption", png.filename().string()));
  }
  const fs::path toml = run_dir / "case.resolved.toml";
  if (fs::is_regular_file(toml)) {
    std::ifstream in(toml);
    std::stringstream text;
    text << in.rdbuf();
    r.heading("Case");
    r.preformatted(text.str(), "case.resolved.toml");
  } else {
    r.heading("Case");
    r.paragraph("case.resolved.toml not found in the run directory.");
  }
  const fs::path out = run_dir / "report.html";
  write_text_atomic(out, r.html());
  return out;
}

}  // namespace panto::render
